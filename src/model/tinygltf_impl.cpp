// The one translation unit that compiles tinygltf's and stb_image's
// implementations. stb_image decodes only the formats glTF allows, with a
// dimension cap so that no header can ask for a huge allocation.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#define STBI_MAX_DIMENSIONS 16384
#include "model/tinygltf.hpp"
