// tinygltf (Debian's libtinygltf-dev 2.7.0, header only) and stb_image,
// configured once. tinygltf's own image decoding and writing are off: images
// are decoded by gltf_loader.cpp's callback, after its size checks.
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <stb/stb_image.h>
#include <tiny_gltf.h>
