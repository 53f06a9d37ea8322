# Smart-Trocar: operating-room awareness from trocar cameras. Layout and contracts: ../shared/DESIGN.md.
cmake_minimum_required(VERSION 3.25)
project(smart_trocar VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ST_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(ST_BUILD_TESTS "Build the Catch2 tests" ON)
option(ST_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; scripts/fuzz)" OFF)

# Warnings as errors on project code only; third-party headers come in as SYSTEM includes.
set(ST_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-error=deprecated-declarations)
if(ST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d features2d aruco ximgproc ml video)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(OpenSSL REQUIRED)

# st_add_library(NAME DIR): one library per folder, sources found recursively so that a new file needs
# no edit here. Public headers sit beside the sources and are included as "folder/file.h".
function(st_add_library name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(FILTER sources EXCLUDE REGEX "/${dir}/(commands|main)[/.]")
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ST_WARNINGS})
endfunction()

st_add_library(st_vision vision)
target_link_libraries(st_vision PUBLIC ${OpenCV_LIBS} Eigen3::Eigen Ceres::ceres)
target_include_directories(st_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

st_add_library(st_analytics analytics)
target_link_libraries(st_analytics PUBLIC Eigen3::Eigen)

# Migrations and web files are embedded at build time (see cmake/embed.cmake).
include(cmake/embed.cmake)
st_embed_files(st_embedded ${CMAKE_CURRENT_SOURCE_DIR}/schema "*.sql;*.yaml;*.json")

st_add_library(st_server server)
target_link_libraries(st_server PUBLIC st_vision st_analytics st_embedded SQLite::SQLite3 nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB PkgConfig::CAIRO OpenSSL::SSL OpenSSL::Crypto Threads::Threads)
target_compile_definitions(st_server PUBLIC ST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# The executable: main plus every command file. Commands register themselves (server/cli/registry.h);
# they are linked as objects, not from an archive, so that their registrations are never dropped.
file(GLOB st_command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/commands/*.cpp)
add_executable(smart-trocar server/main.cpp ${st_command_sources})
target_link_libraries(smart-trocar PRIVATE st_server)
target_compile_options(smart-trocar PRIVATE ${ST_WARNINGS})

if(ST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ST_FUZZ)
  add_subdirectory(fuzz)
endif()
