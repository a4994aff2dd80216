# Writes the SPIR-V file SPV (compiled from SOURCE) as a C++ source OUT defining
# vki::shaders::NAME().
file(READ ${SPV} _hex HEX)
string(LENGTH "${_hex}" _len)
math(EXPR _words "${_len} / 8")
set(_body "")
set(_i 0)
while(_i LESS _len)
  # SPIR-V words are little-endian in the file.
  string(SUBSTRING "${_hex}" ${_i} 8 _w)
  string(SUBSTRING "${_w}" 6 2 _b3)
  string(SUBSTRING "${_w}" 4 2 _b2)
  string(SUBSTRING "${_w}" 2 2 _b1)
  string(SUBSTRING "${_w}" 0 2 _b0)
  string(APPEND _body "0x${_b3}${_b2}${_b1}${_b0}u,")
  math(EXPR _i "${_i} + 8")
  math(EXPR _col "(${_i} / 8) % 8")
  if(_col EQUAL 0)
    string(APPEND _body "\n")
  endif()
endwhile()
file(WRITE ${OUT} "// Generated from ${SOURCE} by cmake/EmbedSpirv.cmake: do not edit.\n"
  "#include \"shaders/spirv.hpp\"\n"
  "namespace vki::shaders {\n"
  "namespace {\nconst std::uint32_t kWords[${_words}] = {\n${_body}};\n}\n"
  "std::span<const std::uint32_t> ${NAME}() { return kWords; }\n"
  "}  // namespace vki::shaders\n")
