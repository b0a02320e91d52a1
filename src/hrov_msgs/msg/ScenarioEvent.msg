# Scenario control between the scripted operator and the scenario runner.
Header header
string event                 # e.g. done, failed
string detail
