# One library per layer, compiled against a view of the source tree that holds only its own
# folder and the folders below it (symbolic links under build/layers/), so that an include
# climbing a layer fails to build instead of waiting for tools/check/layers to notice. The
# allowed graph is written in tools/check/layers.
#
#   jamlab_layer(<target> ROOT <source folder> FOLDERS <own and lower folders>...)
function(jamlab_layer target)
  cmake_parse_arguments(L "" "ROOT" "FOLDERS" ${ARGN})
  set(view ${CMAKE_BINARY_DIR}/layers/${target})
  file(REMOVE_RECURSE ${view})
  file(MAKE_DIRECTORY ${view})
  foreach(folder ${L_FOLDERS})
    file(CREATE_LINK ${L_ROOT}/${folder} ${view}/${folder} SYMBOLIC)
  endforeach()
  target_include_directories(${target} PUBLIC ${view})
endfunction()
