#!/usr/bin/python3
"""make goldens: re-run every scenario that has a golden file and rewrite the golden values
(tolerances are kept). Never run implicitly; review the diff before committing.

  /usr/bin/python3 tests/scenarios/refresh_goldens.py [NAME ...]   (default: every golden)"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402


def main():
    names = sorted(f[:-5] for f in os.listdir(os.path.join(regression.HERE, 'golden')) if f.endswith('.json'))
    unknown = [n for n in sys.argv[1:] if n not in names]
    if unknown:
        print('refresh_goldens: no golden for %s (have: %s)' % (', '.join(unknown), ', '.join(names)))
        return 2
    names = sys.argv[1:] or names
    for name in names:
        path = regression.golden_path(name)
        with open(path) as f:
            golden = json.load(f)
        out = tempfile.mkdtemp(prefix='golden_%s_' % name)
        rc, m, log = regression.run(name, out)
        if rc != 0:
            print('%s: the scenario fails its criteria; golden not refreshed\n%s' % (name, log[-2000:]))
            return 1
        for k in golden:
            old = golden[k]['value']
            golden[k]['value'] = regression.lookup(m, k)
            if old != golden[k]['value']:
                print('%s: %s %r -> %r' % (name, k, old, golden[k]['value']))
        with open(path, 'w') as f:
            json.dump(golden, f, indent=2)
            f.write('\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
