# The example built against an installed ewdls through find_package (the other way is
# pkg-config, see gamma_point.c):
#   cmake -S examples -B /tmp/ex -DCMAKE_PREFIX_PATH=PREFIX && cmake --build /tmp/ex
cmake_minimum_required(VERSION 3.20)
project(ewdls-example LANGUAGES C)
find_package(ewdls 3.0 REQUIRED)
add_executable(gamma_point gamma_point.c)
# ewdls::ewdls is the shared library; ewdls::ewdls_static links everything in.
option(EWDLS_EXAMPLE_STATIC "link libewdls.a" OFF)
if(EWDLS_EXAMPLE_STATIC)
  target_link_libraries(gamma_point PRIVATE ewdls::ewdls_static)
else()
  target_link_libraries(gamma_point PRIVATE ewdls::ewdls)
endif()
