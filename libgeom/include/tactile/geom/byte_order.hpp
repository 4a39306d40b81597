#pragma once
// Internal to the libraries: binary values in a file's byte order, for the PLY readers of
// libgeom (meshes) and libeval (clouds).
#include <cstring>

namespace tactile::geom::detail {

constexpr bool kHostIsLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// Whether a file written big-endian (or not) must be byte-swapped on this host.
constexpr bool needs_swap(bool file_is_big_endian) {
  return file_is_big_endian == kHostIsLittleEndian;
}

// The unsigned 1-, 2-, 4- or 8-byte value at p (unaligned), byte-swapped when `swap`.
template <typename Bits>
Bits load_bits(const void* p, bool swap) {
  Bits bits;
  std::memcpy(&bits, p, sizeof bits);
  if (swap) {
    if constexpr (sizeof(Bits) == 2) bits = static_cast<Bits>(__builtin_bswap16(bits));
    if constexpr (sizeof(Bits) == 4) bits = __builtin_bswap32(bits);
    if constexpr (sizeof(Bits) == 8) bits = __builtin_bswap64(bits);
  }
  return bits;
}

}  // namespace tactile::geom::detail
