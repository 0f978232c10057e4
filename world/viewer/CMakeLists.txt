# usv_viewer: the web view of a hunt (live from the growing run log, or a replay).
# The page (web/) is plain HTML/JS, compiled into the binary; no build step, no CDN.
set(USV_VIEWER_WEB_FILES index.html viewer.css viewer.js)
set(web_sources "")
foreach(f ${USV_VIEWER_WEB_FILES})
  list(APPEND web_sources ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
endforeach()
string(REPLACE ";" "|" web_list "${USV_VIEWER_WEB_FILES}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
          -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DFILES=${web_list}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  DEPENDS ${web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
  COMMENT "Embedding the viewer web page"
  VERBATIM)

usv_library(usv_viewer_feed usv::viewer_feed STATIC run_feed.cpp)
target_include_directories(usv_viewer_feed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_viewer_feed PUBLIC usv::record usv::json Threads::Threads)

usv_executable(usv_viewer main.cpp viewer_server.cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
target_include_directories(usv_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(usv_viewer PRIVATE usv::viewer_feed usv::cli usv::json PkgConfig::HTTPLIB)
