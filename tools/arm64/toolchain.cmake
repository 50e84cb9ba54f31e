# Cross build for arm64 (aarch64) with Debian 12's cross toolchain
# (crossbuild-essential-arm64) against a sysroot of Debian 12 arm64 packages
# (tools/arm64/sysroot.sh). Tests run under qemu-user through the emulator.
#   cmake -S . -B build/arm64 -DCMAKE_TOOLCHAIN_FILE=tools/arm64/toolchain.cmake -DRT_ARM64_SYSROOT=/path/to/sysroot
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

if(NOT RT_ARM64_SYSROOT)
  set(RT_ARM64_SYSROOT "$ENV{RT_ARM64_SYSROOT}")
endif()
if(NOT RT_ARM64_SYSROOT OR NOT EXISTS "${RT_ARM64_SYSROOT}/usr/include/aarch64-linux-gnu")
  message(FATAL_ERROR "RT_ARM64_SYSROOT: '${RT_ARM64_SYSROOT}' is not an arm64 sysroot (expected usr/include/aarch64-linux-gnu in it; tools/arm64/sysroot.sh makes one)")
endif()
# Seen by try_compile's nested projects too.
set(CMAKE_TRY_COMPILE_PLATFORM_VARIABLES RT_ARM64_SYSROOT)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_SYSROOT "${RT_ARM64_SYSROOT}")
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_FIND_ROOT_PATH "${RT_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)  # idlc and other generators: the host's
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(ENV{PKG_CONFIG_SYSROOT_DIR} "${RT_ARM64_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR} "${RT_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${RT_ARM64_SYSROOT}/usr/share/pkgconfig")

# The libraries' own dependencies are found inside the sysroot at link time.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${RT_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu -Wl,-rpath-link,${RT_ARM64_SYSROOT}/lib/aarch64-linux-gnu")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${CMAKE_EXE_LINKER_FLAGS_INIT}")

# Test discovery and ctest run the arm64 binaries under qemu-user.
find_program(RT_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${RT_QEMU_AARCH64};-L;${RT_ARM64_SYSROOT}")
