# cmake -P: writes OUT, a C++ file defining FUNCTION (in ssf::cli) that returns the
# text of IN, so a YAML default ships inside the binary. -DIN= -DOUT= -DFUNCTION=
file(READ "${IN}" content)
string(FIND "${content}" ")ssf_embedded\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string terminator )ssf_embedded\"")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${IN} by tools/ssf/embed_text.cmake; do not edit.\n#include <string>\n\nnamespace ssf::cli {\nconst std::string& ${FUNCTION}() {\n  static const std::string text = R\"ssf_embedded(${content})ssf_embedded\";\n  return text;\n}\n}  // namespace ssf::cli\n")
file(RENAME "${OUT}.tmp" "${OUT}")
