# The page `shapeprint serve` serves: web/'s own files and three.js (web/node_modules, put there
# by `npm ci` in scripts/install-deps.sh, pinned by web/package-lock.json), copied into
# share/shapeprint/web of the build tree and installed there, beside bin/.
set(SHAPEPRINT_WEB_DIR ${PROJECT_BINARY_DIR}/share/shapeprint/web)
file(GLOB SHAPEPRINT_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html
     ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css)
set(SHAPEPRINT_THREE_FILES ${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.module.js
    ${PROJECT_SOURCE_DIR}/web/node_modules/three/build/three.core.js)
set(web_outputs)
foreach(source ${SHAPEPRINT_WEB_FILES})
  get_filename_component(name ${source} NAME)
  list(APPEND web_outputs ${SHAPEPRINT_WEB_DIR}/${name})
  add_custom_command(OUTPUT ${SHAPEPRINT_WEB_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${SHAPEPRINT_WEB_DIR}/${name}
                     DEPENDS ${source})
endforeach()
foreach(source ${SHAPEPRINT_THREE_FILES})
  get_filename_component(name ${source} NAME)
  if(EXISTS ${source})
    list(APPEND web_outputs ${SHAPEPRINT_WEB_DIR}/vendor/${name})
    add_custom_command(OUTPUT ${SHAPEPRINT_WEB_DIR}/vendor/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy ${source} ${SHAPEPRINT_WEB_DIR}/vendor/${name}
                       DEPENDS ${source})
  else()
    message(WARNING "${source} is missing (run scripts/install-deps.sh): the page's 3-D view "
                    "will say that three.js is not installed")
  endif()
endforeach()
add_custom_target(shapeprint_web_page ALL DEPENDS ${web_outputs})
install(DIRECTORY ${SHAPEPRINT_WEB_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shapeprint/web)
