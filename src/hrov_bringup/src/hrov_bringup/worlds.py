"""World files: a world name (hrov_sim/worlds/NAME.yaml) or a path to the file."""
import os


class WorldNotFound(Exception):
    pass


def find_package_path(pkg):
    import rospkg
    return rospkg.RosPack().get_path(pkg)


def resolve_world(world):
    """The absolute path of a world given by name or path; WorldNotFound when there is no file."""
    if os.path.sep in world or world.endswith('.yaml'):
        path = os.path.abspath(world)
    else:
        path = os.path.join(find_package_path('hrov_sim'), 'worlds', world + '.yaml')
    if not os.path.isfile(path):
        raise WorldNotFound('world %r not found (%s)' % (world, path))
    return path
