#include "render/gl_api.hpp"

namespace attitude::render::gl {

const char* load(Api& api, GetProcAddress get) {
#define ATTITUDE_GL_LOAD(type, name)                    \
    api.name = reinterpret_cast<type>(get("gl" #name)); \
    if (!api.name) return "gl" #name;
    ATTITUDE_GL_FUNCTIONS(ATTITUDE_GL_LOAD)
#undef ATTITUDE_GL_LOAD
    return nullptr;
}

}  // namespace attitude::render::gl
