// tinygltf's implementation (Debian's libtinygltf-dev is its header), compiled here rather
// than linked from libtinygltf.so so that the sanitizers and the fuzzer see into it. Images
// are not decoded by tinygltf (loader/gltf.cpp keeps their bytes and decodes them itself),
// nor written.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE_FALLBACK
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wunused-parameter"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <tiny_gltf.h>
