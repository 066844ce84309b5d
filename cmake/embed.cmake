# chuteflow_embed_text(OUT_CPP SYMBOL FILE): compile a text file into the binary as a
# `std::string_view SYMBOL()` in namespace cf::embedded, regenerated when the file changes.
function(chuteflow_embed_text out_cpp symbol file)
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out_cpp} -DSYMBOL=${symbol} -P
            ${PROJECT_SOURCE_DIR}/cmake/embed_run.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/embed_run.cmake
    COMMENT "Embedding ${file}")
endfunction()
