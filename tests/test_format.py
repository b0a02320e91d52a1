"""Every C++ file of the stack is formatted by .clang-format (Google style, 100 columns;
issue 16). Reformat with: clang-format -i $(git ls-files '*.cpp' '*.h')."""
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpp_files():
    out = subprocess.run(['git', 'ls-files', '*.cpp', '*.h'], cwd=ROOT, stdout=subprocess.PIPE,
                         universal_newlines=True, check=True).stdout.split()
    return [f for f in out if os.path.exists(os.path.join(ROOT, f))]


def test_cpp_is_clang_formatted():
    files = cpp_files()
    assert len(files) > 100, files
    r = subprocess.run(['clang-format', '--dry-run', '-Werror'] + files, cwd=ROOT,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    bad = sorted({line.split(':')[0] for line in r.stdout.splitlines() if ': error:' in line})
    assert r.returncode == 0, '%d files not formatted (clang-format -i FILE):\n  %s' % (len(bad), '\n  '.join(bad))
