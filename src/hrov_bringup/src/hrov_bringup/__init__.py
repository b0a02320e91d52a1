"""HROV bringup: scenarios, the scenario runner, metrics and figures from bags."""
