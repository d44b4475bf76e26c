# isolayer_bundle_viewer(TARGET): builds the toolpath viewer page in the build tree (npm ci
# installs package-lock.json's three.js and esbuild; build.mjs bundles them into one HTML
# file) and compiles it into TARGET as isolayer::viewer_template(). node and npm are required:
# without them, or without the npm registry on a first build, the build fails (no fallback).
find_program(ISOLAYER_NODE node REQUIRED)
find_program(ISOLAYER_NPM npm REQUIRED)

function(isolayer_bundle_viewer target)
  set(src ${PROJECT_SOURCE_DIR}/tools/viewer)
  set(dir ${CMAKE_BINARY_DIR}/viewer)
  file(MAKE_DIRECTORY ${dir})
  add_custom_command(OUTPUT ${dir}/npm-ci.stamp
    COMMAND ${CMAKE_COMMAND} -E copy ${src}/package.json ${src}/package-lock.json ${dir}
    COMMAND ${ISOLAYER_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${dir}/npm-ci.stamp
    WORKING_DIRECTORY ${dir}
    DEPENDS ${src}/package.json ${src}/package-lock.json
    COMMENT "npm ci: three.js and esbuild for the toolpath viewer")
  file(GLOB sources CONFIGURE_DEPENDS ${src}/src/*)
  add_custom_command(OUTPUT ${dir}/viewer.html
    COMMAND ${ISOLAYER_NODE} ${src}/build.mjs ${dir}/viewer.html
    WORKING_DIRECTORY ${dir}
    DEPENDS ${dir}/npm-ci.stamp ${src}/build.mjs ${sources}
    COMMENT "Bundling the toolpath viewer")
  isolayer_embed_at_build(${target} isolayer viewer_template ${dir}/viewer.html)
endfunction()
