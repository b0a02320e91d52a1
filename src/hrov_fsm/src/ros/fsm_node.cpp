#include "hrov_common/nodelet_node.h"
int main(int argc, char** argv) { return hrov::runNodelet(argc, argv, "fsm", "hrov_fsm/FsmNodelet"); }
