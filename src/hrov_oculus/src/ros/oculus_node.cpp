// Stand-alone node: the OculusNodelet in its own process (same code, same topics).
#include "hrov_common/nodelet_node.h"

int main(int argc, char** argv) {
  return hrov::runNodelet(argc, argv, "oculus", "hrov_oculus/OculusNodelet");
}
