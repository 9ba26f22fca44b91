# phri-viz's page: three.js and urdf-loader from npm, locked by web/package-lock.json, bundled by
# esbuild into the build tree at build time (never committed; no network when the page runs).
# npm ci also brings puppeteer-core, which tests/integration/viz_page.sh drives Debian's chromium with.
find_program(PHRI_NODE node)
find_program(PHRI_NPM npm)
if(NOT PHRI_NODE OR NOT PHRI_NPM)
  message(FATAL_ERROR "phri: node or npm not found (Debian packages: nodejs npm); run deploy/install-deps.sh")
endif()

set(web_source "${CMAKE_CURRENT_SOURCE_DIR}/web")
set(web_build "${CMAKE_CURRENT_BINARY_DIR}/web")
set(PHRI_VIZ_WEB_DIST "${web_build}/dist" CACHE INTERNAL "phri-viz's built page")
set(PHRI_VIZ_NODE_MODULES "${web_build}/node_modules" CACHE INTERNAL "npm ci of viz/web, for the page test")
set(dist "${PHRI_VIZ_WEB_DIST}")

add_custom_command(OUTPUT "${web_build}/npm-ci.stamp"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${web_build}"
  COMMAND ${CMAKE_COMMAND} -E copy "${web_source}/package.json" "${web_source}/package-lock.json" "${web_build}/"
  COMMAND ${PHRI_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch "${web_build}/npm-ci.stamp"
  WORKING_DIRECTORY "${web_build}"
  DEPENDS "${web_source}/package.json" "${web_source}/package-lock.json"
  COMMENT "npm ci: the page's packages (viz/web/package-lock.json)")

file(GLOB page_sources CONFIGURE_DEPENDS "${web_source}/src/*.js")
# Bundled from a copy in the build tree, so that esbuild resolves the build tree's node_modules.
add_custom_command(OUTPUT "${dist}/phri-viz.js" "${dist}/index.html" "${dist}/style.css"
  COMMAND ${CMAKE_COMMAND} -E copy_directory "${web_source}/src" "${web_build}/src"
  COMMAND "${web_build}/node_modules/.bin/esbuild" "${web_build}/src/main.js" --bundle --format=esm --minify
          --log-level=warning "--outfile=${dist}/phri-viz.js"
  COMMAND ${CMAKE_COMMAND} -E copy "${web_source}/index.html" "${web_source}/style.css" "${dist}/"
  DEPENDS ${page_sources} "${web_source}/index.html" "${web_source}/style.css" "${web_build}/npm-ci.stamp"
  COMMENT "esbuild: phri-viz's page")
add_custom_target(phri-viz-web ALL DEPENDS "${dist}/phri-viz.js" "${dist}/index.html" "${dist}/style.css")
install(DIRECTORY "${dist}/" DESTINATION "${PHRI_DATA_INSTALL_DIR}/viz-web")
