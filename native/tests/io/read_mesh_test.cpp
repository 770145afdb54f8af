#include <gtest/gtest.h>
#include "symcorr/io/read_mesh.h"
TEST(ReadMeshTest, placeholder_missing_file) { EXPECT_THROW(symcorr::read_mesh("/nonexistent.off"), std::exception); }
