"""HROV operator station: scripted operator, console, teleop."""
