# Cross-building aca for an arm64 controller box with Debian's cross compiler
# (g++-aarch64-linux-gnu); run the result on the host under qemu-aarch64 (qemu-user):
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
#         -DACA_WITH_FREENECT=OFF -DACA_BUILD_TESTS=OFF
#   cmake --build build-aarch64 --target aca
#   qemu-aarch64 -L /usr/aarch64-linux-gnu build-aarch64/aca sim --scenario scenarios/paper.toml
# (or `make cross-aarch64`). Libraries come from the arm64 sysroot only; header-only ones (Eigen,
# toml++) from the host. libfreenect and libsystemd need their :arm64 packages (dpkg
# --add-architecture arm64); without them the build leaves the Kinect backend and sd_notify out.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
# pkg-config sees the arm64 libraries only, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")
