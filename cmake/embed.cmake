# st_embed_files(TARGET DIR GLOBS): compiles every file of DIR matching GLOBS into a library that exposes
#   const st::EmbeddedFile* st::embedded_files(std::size_t* count);
# so that migrations and specs ship inside the executable and cannot drift from the binary.
function(st_embed_files target dir globs)
  set(patterns)
  foreach(g ${globs})
    list(APPEND patterns ${dir}/${g})
  endforeach()
  file(GLOB files CONFIGURE_DEPENDS ${patterns})
  list(SORT files)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}.cpp)
  # A list in COMMAND would be split into separate arguments; pass it as one with escaped separators.
  string(REPLACE ";" "$<SEMICOLON>" files_arg "${files}")
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DDIR=${dir} "-DFILES=${files_arg}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_gen.cmake
    DEPENDS ${files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_gen.cmake
    COMMENT "Embedding ${dir}"
    VERBATIM)
  add_library(${target} STATIC ${out})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()
