#pragma once
// Mesh comparisons shared by the I/O tests.
#include <gtest/gtest.h>

#include "warpkit/mesh/mesh.h"

namespace warpkit {

/// `back` (a file read back) has exactly `expected`'s geometry: positions, normals, texture
/// coordinates and every face and corner index, number for number.
inline void expect_same_geometry(const Mesh& back, const Mesh& expected) {
  EXPECT_EQ(back.positions, expected.positions);
  EXPECT_EQ(back.normals, expected.normals);
  EXPECT_EQ(back.uvs, expected.uvs);
  EXPECT_EQ(back.face_offsets, expected.face_offsets);
  EXPECT_EQ(back.corner_positions, expected.corner_positions);
  EXPECT_EQ(back.corner_normals, expected.corner_normals);
  EXPECT_EQ(back.corner_uvs, expected.corner_uvs);
}

}  // namespace warpkit
