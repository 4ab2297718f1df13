// The one source of a precompiled-header host target (cmake/precompiled_headers.cmake): the
// target exists to compile the header, so its own object is empty.
