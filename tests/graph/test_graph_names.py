"""Every topic, publisher, subscriber and parameter name of the simulated stack is what
tests/graph/expected_graph.txt lists (issue 16: relative names keep today's resolved names)."""
import os
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))


def test_resolved_names_unchanged():
    r = subprocess.run(['/usr/bin/python3', os.path.join(HERE, 'graph_names.py')],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True,
                       timeout=400)
    assert r.returncode == 0, r.stdout[-6000:]
