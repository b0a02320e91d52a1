"""Every shipped YAML configuration is loaded by a test through the reader its node uses
(issue 16: "one test that loads every shipped YAML", as cartographer's configuration-files
test). The C++ packages' config_files_test gtests load their files with hrov::ParamLoader
(unknown keys refused, bounds checked), each walking its own config/ directory so that a new
file cannot escape; files of hrov_bringup/config are loaded by the package whose nodelet reads
them. This test makes sure that holds for every file, and loads the Python nodes' files."""
import glob
import inspect
import os
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY_PACKAGES = ('hrov_camera', 'hrov_operator')  # Python nodes: their own tests load the files


def _read(paths):
    return ''.join(open(p).read() for p in paths)


def test_every_cpp_package_config_dir_is_walked_by_its_config_files_test():
    missing = []
    for d in sorted(glob.glob(os.path.join(ROOT, 'src', '*', 'config'))):
        pkg = d.split(os.sep)[-2]
        if pkg in PY_PACKAGES or pkg == 'hrov_bringup' or not glob.glob(os.path.join(d, '*.yaml')):
            continue
        t = os.path.join(ROOT, 'src', pkg, 'test', 'config_files_test.cpp')
        if not os.path.exists(t) or not any(w in open(t).read() for w in ('directory_iterator', 'readdir', 'yamlFilesIn')):
            missing.append(pkg)
    assert not missing, 'no config_files_test walking config/ in: ' + ', '.join(missing)


def test_every_bringup_config_file_is_loaded_by_some_config_files_test():
    tests = _read(glob.glob(os.path.join(ROOT, 'src', '*', 'test', 'config_files_test.cpp')))
    files = sorted(os.path.basename(y) for y in glob.glob(os.path.join(ROOT, 'src', 'hrov_bringup', 'config', '*.yaml')))
    assert files
    missing = [f for f in files if '"%s"' % f not in tests and '/%s"' % f not in tests]
    assert not missing, 'hrov_bringup/config files loaded by no config_files_test: ' + ', '.join(missing)


def test_python_packages_config_files():
    # hrov_operator: its tests name the file they load.
    op_tests = _read(glob.glob(os.path.join(ROOT, 'src', 'hrov_operator', 'test', '*.py')))
    for y in glob.glob(os.path.join(ROOT, 'src', 'hrov_operator', 'config', '*.yaml')):
        assert os.path.basename(y) in op_tests, y
    # hrov_camera: every key of camera_stream.yaml is a StreamConfig field or one of the node's
    # own three, and the shipped values pass StreamConfig.validate().
    sys.path.insert(0, os.path.join(ROOT, 'src', 'hrov_camera', 'src'))
    from hrov_camera import rtp_stream
    with open(os.path.join(ROOT, 'src', 'hrov_camera', 'config', 'camera_stream.yaml')) as f:
        cfg = yaml.safe_load(f)
    fields = set(inspect.signature(rtp_stream.StreamConfig.__init__).parameters) - {'self'}
    node_keys = {'topic', 'frame_id', 'diagnostics_period_s'}
    assert set(cfg) <= fields | node_keys, set(cfg) - fields - node_keys
    rtp_stream.StreamConfig(**{k: v for k, v in cfg.items() if k in fields}).validate()
