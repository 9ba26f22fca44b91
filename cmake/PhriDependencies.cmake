# Finds every third-party dependency. Each failure names the Debian package that provides it;
# deploy/install-deps.sh installs all of them.
find_package(PkgConfig)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "phri: pkg-config not found (Debian package: pkg-config); run deploy/install-deps.sh")
endif()

macro(phri_require_pkgconfig target module debian_package)
  pkg_check_modules(${target} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT ${target}_FOUND)
    message(FATAL_ERROR "phri: pkg-config module '${module}' not found (Debian package: ${debian_package}); run deploy/install-deps.sh")
  endif()
endmacro()

macro(phri_require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "phri: CMake package '${name}' not found (Debian package: ${debian_package}); run deploy/install-deps.sh")
  endif()
endmacro()

phri_require_pkgconfig(LCM lcm "liblcm-dev and libglib2.0-dev")
phri_require_pkgconfig(IPOPT ipopt coinor-libipopt-dev)
# One Bullet precision for every target: double.
phri_require_pkgconfig(BULLET bullet-float64 libbullet-dev)
# gperftools' tcmalloc as the process allocator: Ipopt 3.11 allocates and frees thousands of
# small objects per QP (observer lists, cached vectors); measured, a warm replan takes ×0.85.
phri_require_pkgconfig(TCMALLOC libtcmalloc_minimal libgoogle-perftools-dev)

phri_require_package(Eigen3 libeigen3-dev 3.3 NO_MODULE)
phri_require_package(fcl libfcl-dev)
phri_require_package(urdfdom liburdfdom-dev)
phri_require_package(yaml-cpp libyaml-cpp-dev)
phri_require_package(nlohmann_json nlohmann-json3-dev 3.2)
phri_require_package(CLI11 libcli11-dev)
phri_require_package(spdlog libspdlog-dev)
phri_require_package(fmt libfmt-dev)
# HMAC-SHA256 of the commands that move the arm, when a key is configured (common/bus/command_auth).
phri_require_package(OpenSSL libssl-dev)

# phri-viz's HTTP and WebSocket server: Boost.Beast (header-only, with Asio) and a thread.
phri_require_package(Boost libboost-dev 1.74)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

# The `phri` Python module (python/): pybind11 and the interpreter's headers.
# Debian's python3 (with python3-numpy), not whichever python3 is first on PATH (a pyenv or a
# virtualenv may lack numpy); -DPython3_EXECUTABLE=... chooses another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
phri_require_package(Python3 "python3-dev" COMPONENTS Interpreter Development.Module)
phri_require_package(pybind11 "pybind11-dev" CONFIG)

find_program(LCM_GEN_EXECUTABLE lcm-gen)
if(NOT LCM_GEN_EXECUTABLE)
  message(FATAL_ERROR "phri: lcm-gen not found (Debian package: liblcm-bin); run deploy/install-deps.sh")
endif()

if(PHRI_BUILD_TESTS)
  phri_require_package(GTest "libgtest-dev and libgmock-dev")
endif()
if(PHRI_BUILD_BENCHMARKS)
  phri_require_package(benchmark libbenchmark-dev)
endif()
