# tactile_add_part(NAME SOURCES ... LIBS ... [INCLUDES ...] COMPONENT C)
#
# One optional part as a module, libtactile_part_NAME.so, which the libraries dlopen on the
# first call that needs it (libgeom/include/tactile/geom/optional_part.hpp). Built into
# build/lib/tactile (found from build/bin as ../lib/tactile) and installed into
# LIBDIR/tactile. The static tactile libraries it links stay private to it
# (--exclude-libs), so its copy of them can never interpose on the program's. Its own
# sources keep default visibility, as in a program linked with the third-party library:
# that library's template code (PCL's filters, say) resolves to one instance for both.
set(TACTILE_PART_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/tactile)
function(tactile_add_part name)
  cmake_parse_arguments(ARG "" "COMPONENT" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(target tactile_part_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  tactile_warnings(${target})
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TACTILE_PART_OUTPUT_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  if(ARG_INCLUDES)
    target_include_directories(${target} SYSTEM PRIVATE ${ARG_INCLUDES})
  endif()
  target_link_options(${target} PRIVATE LINKER:--exclude-libs,ALL LINKER:--no-undefined)
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tactile
          COMPONENT ${ARG_COMPONENT})
  set_property(GLOBAL APPEND PROPERTY TACTILE_PART_TARGETS ${target})
endfunction()

# tactile_uses_parts(TARGET): TARGET (a program or test) is built after every part module,
# so that a test run finds them all beside it.
function(tactile_uses_parts target)
  set_property(GLOBAL APPEND PROPERTY TACTILE_PART_USERS ${target})
endfunction()

# Called once at the end of the top-level CMakeLists (TactileInstall.cmake).
function(tactile_wire_parts)
  get_property(parts GLOBAL PROPERTY TACTILE_PART_TARGETS)
  get_property(users GLOBAL PROPERTY TACTILE_PART_USERS)
  if(parts)
    foreach(user ${users})
      if(TARGET ${user})
        add_dependencies(${user} ${parts})
      endif()
    endforeach()
  endif()
endfunction()

# The parts configured on, for optional_part.cpp's messages.
set(TACTILE_PARTS_BUILT "")
foreach(part CAD ROS PCL FREENECT)
  if(TACTILE_WITH_${part})
    string(TOLOWER ${part} lower)
    list(APPEND TACTILE_PARTS_BUILT ${lower})
  endif()
endforeach()
string(REPLACE ";" "," TACTILE_PARTS_BUILT "${TACTILE_PARTS_BUILT}")
