"""The headless snapshot renderer draws a known scene where it should."""
import math

import numpy as np
import pytest
from matplotlib import image as mpimg

from hrov_operator import palette, snapshots

import bagfix

WORLD = {'obstacles': [{'name': 'rock', 'type': 'sphere', 'center': [10.0, 30.0, 6.0], 'radius': 2.0,
                        'color': [0.0, 0.0, 1.0]}]}


def rgb_at(img, col, row):
    return np.array(img[int(round(row)), int(round(col)), :3]) * 255.0


def near(rgb, ref, tol=40):
    return float(np.max(np.abs(np.asarray(rgb) - np.asarray(ref)))) <= tol


def test_top_view_puts_the_vehicle_at_its_pixel(tmp_path):
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'), pose=(20.0, 10.0, 5.0, 0.0))
    out = str(tmp_path / 'top.png')
    size = (800, 700)
    res = snapshots.render(bag, 10.0, out, view='top', world=WORLD, size=size)
    img = mpimg.imread(out)
    assert img.shape[:2] == (size[1], size[0])
    ext = res['extent']
    # equal metres per pixel on both axes
    W, H = size
    mx = (ext[1] - ext[0]) / (snapshots.TOP_AXES[2] * W)
    my = (ext[3] - ext[2]) / (snapshots.TOP_AXES[3] * H)
    assert mx == pytest.approx(my, rel=1e-6)
    # vehicle (nav estimate) at north 20, east 10 -> map x 10, y 20, heading north
    col, row = snapshots.pixel_of(ext, size, 10.0, 20.0)
    assert near(rgb_at(img, col, row), palette.VEHICLE), rgb_at(img, col, row)
    # its nose points north (up): red a little above the centre, not below
    ahead = snapshots.pixel_of(ext, size, 10.0, 20.0 + 0.6 * (ext[1] - ext[0]) / 40.0 * 0.6)
    behind = snapshots.pixel_of(ext, size, 10.0, 20.0 - 0.6 * (ext[1] - ext[0]) / 40.0)
    assert near(rgb_at(img, *ahead), palette.VEHICLE)
    assert not near(rgb_at(img, *behind), palette.VEHICLE)
    # the obstacle from the world file (blue disc at north 10, east 30)
    col, row = snapshots.pixel_of(ext, size, 30.0, 10.0)
    assert near(rgb_at(img, col, row), (0, 0, 255), tol=70)
    # the task target (green cross at north 30, east 10) and empty water elsewhere
    col, row = snapshots.pixel_of(ext, size, 10.0, 30.0)
    assert near(rgb_at(img, col, row), palette.TARGET, tol=60)
    col, row = snapshots.pixel_of(ext, size, 25.0, 25.0)
    assert near(rgb_at(img, col, row), palette.BACKGROUND, tol=10)


def test_vehicle_moves_with_time(tmp_path):
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    sc = snapshots.load_scene(bag, 5.0)
    x, y, z, yaw = sc.vehicle
    assert (x, y, z) == pytest.approx((5.0, 10.0, -2.5))
    assert yaw == pytest.approx(math.pi / 2)       # NED heading 0 = ENU yaw 90 deg
    assert len(sc.trajectory) == 51
    assert sc.mode == 'AUV-T' and sc.alert is None
    assert snapshots.load_scene(bag, 7.0).alert == 'obstacle at 8.0 m'


def test_3d_view_and_markers(tmp_path):
    from visualization_msgs.msg import Marker, MarkerArray
    import rosbag
    import rospy
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    with rosbag.Bag(bag, 'a') as b:
        ma = MarkerArray()
        mk = Marker()
        mk.header.frame_id = 'map_ned'
        mk.ns, mk.id, mk.type = 'tether', 0, Marker.LINE_STRIP
        from geometry_msgs.msg import Point
        mk.points = [Point(0, 0, 0), Point(5, 2, 3), Point(14, 7, 4)]
        mk.pose.orientation.w = 1.0
        ma.markers.append(mk)
        b.write('/hrov/tether/marker', mk, rospy.Time.from_sec(4.0))
    sc = snapshots.load_scene(bag, 8.0)
    pts = snapshots.marker_points(sc.markers[('/hrov/tether/marker', 'tether', 0)])
    assert pts[-1] == pytest.approx([7.0, 14.0, -4.0])     # NED -> ENU
    out = str(tmp_path / '3d.png')
    snapshots.render(bag, 8.0, out, view='3d', world=WORLD, size=(600, 500))
    img = mpimg.imread(out)
    assert img.shape[:2] == (500, 600)
    flat = (img[:, :, :3] * 255).reshape(-1, 3)
    assert any(near(p, palette.VEHICLE, 30) for p in flat[::7])
    assert any(near(p, palette.TRAJECTORY, 30) for p in flat[::3])
    with pytest.raises(snapshots.SnapshotError):
        snapshots.render(bag, 8.0, out, view='side')


def test_event_times(tmp_path):
    bag = bagfix.write_run_bag(str(tmp_path / 'run.bag'))
    ev = snapshots.event_times(bag)
    assert [(round(t, 1), k) for t, k, _ in ev] == [(0.0, 'mode'), (6.0, 'alert')]
