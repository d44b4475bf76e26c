# isolayer_embed_at_build(TARGET NAMESPACE FUNCTION FILE): compiles FILE into TARGET as
# `std::string_view NAMESPACE::FUNCTION()`. Like isolayer_embed (cmake/Embed.cmake), but run at
# build time, so FILE may be the output of a build step (the viewer page bundled by npm).
# Run as a script (cmake -DIN= -DOUT= -DNS= -DFN= -P EmbedAtBuild.cmake) it writes the source.
if(CMAKE_SCRIPT_MODE_FILE)
  file(READ ${IN} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," hex "${hex}")
  file(WRITE ${OUT}.tmp "#include <string_view>\nnamespace ${NS} {\nstatic const unsigned char data[] = {${hex} 0x00};\n"
       "std::string_view ${FN}() { return {reinterpret_cast<const char*>(data), sizeof(data) - 1}; }\n}\n")
  file(RENAME ${OUT}.tmp ${OUT})
  return()
endif()

set(ISOLAYER_EMBED_AT_BUILD_SCRIPT ${CMAKE_CURRENT_LIST_FILE})
function(isolayer_embed_at_build target ns fn file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}_${fn}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DNS=${ns} -DFN=${fn} -P ${ISOLAYER_EMBED_AT_BUILD_SCRIPT}
    DEPENDS ${file} ${ISOLAYER_EMBED_AT_BUILD_SCRIPT}
    COMMENT "Embedding ${file}")
  target_sources(${target} PRIVATE ${out})
endfunction()
