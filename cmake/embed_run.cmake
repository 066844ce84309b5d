file(READ ${IN} content HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${content}")
file(WRITE ${OUT} "// Generated from ${IN}; do not edit.\n#include <string_view>\nnamespace cf::embedded {\nstatic const unsigned char data_${SYMBOL}[] = {${bytes} 0};\nstd::string_view ${SYMBOL}() { return {reinterpret_cast<const char*>(data_${SYMBOL}), sizeof(data_${SYMBOL}) - 1}; }\n}\n")
