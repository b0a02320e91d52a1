"""scripts/test_summary.py: the count over junit files, the exit status, and each failed case's
name and message printed before the summary line (the part of the output CI shows)."""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, '..', 'scripts', 'test_summary.py')


def run(folder):
    p = subprocess.run(['/usr/bin/python3', SCRIPT, str(folder)], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
    return p.returncode, p.stdout.splitlines()


def test_failed_case_named_before_the_summary(tmp_path):
    (tmp_path / 'pkg').mkdir()
    (tmp_path / 'pkg' / 'r.xml').write_text(
        '<testsuite><testcase classname="recorder.T" name="test_close">'
        '<failure message="assert">Traceback\nAssertionError: a not found</failure></testcase>'
        '<testcase classname="q" name="ok"/><testcase classname="q" name="skip"><skipped/></testcase>'
        '<testcase classname="e" name="err"><error message="crashed"/></testcase></testsuite>')
    rc, out = run(tmp_path)
    assert rc == 1
    assert out[-1] == '1 passed, 2 failed, 1 skipped'
    text = '\n'.join(out[:-1])
    assert 'FAILED pkg/r.xml: recorder.T.test_close' in text
    assert 'AssertionError: a not found' in text
    assert 'FAILED pkg/r.xml: e.err' in text and 'crashed' in text


def test_all_passed_and_nothing_ran(tmp_path):
    (tmp_path / 'a.xml').write_text('<testsuite><testcase classname="a" name="b"/></testsuite>')
    assert run(tmp_path) == (0, ['1 passed, 0 failed'])
    empty = tmp_path / 'empty'
    empty.mkdir()
    assert run(empty) == (1, ['0 passed, 0 failed'])


if __name__ == '__main__':
    sys.exit(subprocess.call(['/usr/bin/python3', '-m', 'pytest', '-q', __file__]))
