"""write_index on a fake run folder."""
import json
import os

import pytest

from hrov_operator import report

PNG = (b'\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x01\x00\x00\x00\x01\x08\x06\x00\x00\x00\x1f\x15\xc4\x89'
       b'\x00\x00\x00\rIDATx\x9cc\xf8\xff\xff?\x00\x05\xfe\x02\xfe\xa7V\x8a\x1d\x00\x00\x00\x00IEND\xaeB`\x82')


def fake_run(d):
    m = {'scenario': 'fake_mission', 'description': 'Descend & <inspect> a wreck.', 'seed': 3, 'world': 'w.yaml',
         'sim_duration_s': 120.5, 'wall_duration_s': 4.0, 'real_time_factor': 30.1,
         'mode_sequence': ['AUV-T', 'ROV-T'], 'operator': {'status': 'done', 'detail': 'all steps played'},
         'criteria': {'waypoints_reached_m': {'value': 0.7, 'bound': 1.0, 'pass': True,
                                              'detail': [{'task': 'wreck', 'error_m': 0.7}]},
                      'depth_hold_error_m': {'value': 0.45, 'bound': 0.3, 'pass': False, 'detail': '2 held'}},
         'passed': False}
    (d / 'metrics.json').write_text(json.dumps(m))
    (d / 'logbook.txt').write_text('     0.00 s  MODE      initial mode AUV-T\n'
                                   '    60.00 s  MODE      AUV-T -> ROV-T (operator)\n'
                                   '    90.00 s  ALARM     obstacle at 8 m\n')
    for f in ('motion.png', 'trajectory_3d.png', 'snapshot_0060.0_top.png', 'snapshot_0060.0_3d.png',
              'console_0060.0.png', 'snapshot_0090.0_top.png', 'console_0005.5.png'):
        (d / f).write_bytes(PNG)


def test_write_index(tmp_path):
    fake_run(tmp_path)
    out = report.write_index(str(tmp_path))
    assert out == os.path.join(str(tmp_path), 'index.html')
    h = open(out).read()
    assert 'fake_mission' in h and 'Descend &amp; &lt;inspect&gt; a wreck.' in h
    assert 'AUV-T &rarr; ROV-T' in h
    assert h.count('class="pass">pass<') == 1 and h.count('class="fail">FAIL<') == 1
    assert 'FAILED' in h
    # figures once each, timeline in time order, grouped per time, console after the views
    for f in ('motion.png', 'trajectory_3d.png'):
        assert h.count('src="%s"' % f) == 1
    order = [h.index('src="%s"' % f) for f in ('console_0005.5.png', 'snapshot_0060.0_top.png', 'snapshot_0060.0_3d.png',
                                               'console_0060.0.png', 'snapshot_0090.0_top.png')]
    assert order == sorted(order)
    assert h.index('t = 5.5 s') < h.index('t = 60.0 s') < h.index('t = 90.0 s')
    # logbook entries attached to their event, and the full logbook
    sec60 = h[h.index('t = 60.0 s'):h.index('t = 90.0 s')]
    assert 'AUV-T -&gt; ROV-T (operator)' in sec60
    assert 'obstacle at 8 m' in h[h.index('t = 90.0 s'):]
    assert '<pre>' in h and 'initial mode AUV-T' in h


def test_timeline_parsing(tmp_path):
    fake_run(tmp_path)
    tl = report.timeline(str(tmp_path))
    assert list(tl) == [5.5, 60.0, 90.0]
    assert tl[60.0] == {'top': 'snapshot_0060.0_top.png', '3d': 'snapshot_0060.0_3d.png', 'console': 'console_0060.0.png'}


def test_errors(tmp_path):
    with pytest.raises(report.ReportError, match='no run folder'):
        report.write_index(str(tmp_path / 'missing'))
    (tmp_path / 'metrics.json').write_text('{broken')
    with pytest.raises(report.ReportError, match='not valid JSON'):
        report.write_index(str(tmp_path))
    os.remove(str(tmp_path / 'metrics.json'))
    h = open(report.write_index(str(tmp_path))).read()
    assert 'no metrics.json' in h and 'no logbook.txt' in h


def test_snapshot_run_on_a_bag(tmp_path):
    import sys
    sys.path.insert(0, os.path.dirname(__file__))
    import bagfix
    bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    made = report.snapshot_run(str(tmp_path), views=('top',), console=False, extra_times=(9.0,))
    assert [os.path.basename(p) for p in made] == ['snapshot_0000.0_top.png', 'snapshot_0006.0_top.png',
                                                  'snapshot_0009.0_top.png']
    h = open(report.write_index(str(tmp_path))).read()
    assert h.index('snapshot_0000.0_top.png') < h.index('snapshot_0006.0_top.png') < h.index('snapshot_0009.0_top.png')
