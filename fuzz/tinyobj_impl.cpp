// tinyobjloader's implementation, in double (the flavour rigid::io links), compiled with the
// fuzz programs' instrumentation instead of linking the prebuilt library.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
