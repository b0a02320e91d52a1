#!/usr/bin/python3
"""Counts test cases over every junit XML under a folder; prints 'N passed, N failed'.

Before that line, each failed case with the first lines of its message (CI shows the end of
the output: the cause of a failure is then next to the verdict).

Exit status 1 when a case failed or errored, or when no test ran at all."""
import os
import sys
import xml.etree.ElementTree as ET


def main(root):
    passed = failed = skipped = 0
    details = []
    for dirpath, _, files in os.walk(root):
        for name in files:
            if not name.endswith('.xml'):
                continue
            path = os.path.join(dirpath, name)
            try:
                tree = ET.parse(path)
            except ET.ParseError as exc:
                print('unreadable result file %s: %s' % (path, exc))
                failed += 1
                continue
            cases = list(tree.iter('testcase'))
            if not cases:
                # A suite that produced no case at all (e.g. a crashed rostest) counts as a failure.
                suite = tree.getroot()
                if int(suite.get('errors', 0) or 0) + int(suite.get('failures', 0) or 0) > 0:
                    failed += 1
                continue
            for case in cases:
                bad = case.find('failure')
                if bad is None:
                    bad = case.find('error')
                if bad is not None:
                    failed += 1
                    text = ((bad.get('message') or '') + '\n' + (bad.text or '')).strip()
                    lines = [ln for ln in text.splitlines() if ln.strip()][-8:]
                    details.append('FAILED %s: %s.%s\n    %s' % (
                        os.path.relpath(path, root), case.get('classname', ''), case.get('name', ''),
                        '\n    '.join(ln[:300] for ln in lines)))
                elif case.find('skipped') is not None:
                    skipped += 1
                else:
                    passed += 1
    for d in details:
        print(d)
    line = '%d passed, %d failed' % (passed, failed)
    if skipped:
        line += ', %d skipped' % skipped
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else 'build/test_results'))
