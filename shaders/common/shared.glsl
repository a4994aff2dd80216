// Lets a file of formulas compile both as GLSL (in shaders) and as C++ (in the CPU reference and
// the host code, through GLM, which mirrors GLSL's types and functions). Include it first; wrap
// the shared part in VKI_SHARED_BEGIN / VKI_SHARED_END.
#ifndef VKI_SHARED_GLSL
#define VKI_SHARED_GLSL

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define VKI_FN inline
#define VKI_SHARED_BEGIN \
  namespace vki::glsl {  \
  using namespace glm;   \
  using uint = std::uint32_t;
#define VKI_SHARED_END }
#else
#define VKI_FN
#define VKI_SHARED_BEGIN
#define VKI_SHARED_END
#endif

#endif
