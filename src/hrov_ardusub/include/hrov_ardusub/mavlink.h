// The MAVLink 2 C library, generated at build time by pymavlink's mavgen from the ardupilotmega
// dialect (which includes common.xml) into devel/include/hrov_ardusub_mavlink (CMakeLists.txt;
// generated at every fresh build, never committed).
// The link uses only the *_status / *_buffer variants of the helpers, with its own parser and
// sender state, so no static per-channel state of the library is shared between links.
#pragma once
#include <hrov_ardusub_mavlink/ardupilotmega/mavlink.h>
