// checkPlyForAssimp (components/loader/ply_check.h): valid ASCII and binary PLY files pass,
// whatever assimp 5.2 would hang on, overrun or over-allocate for is refused with the file and
// the line named, and files assimp does not read as PLY are not looked at.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "components/loader/ply_check.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::checkPlyForAssimp;

class PlyCheckTest : public ::testing::Test {
 protected:
  /// Writes `content` to a file named `name` in the test's folder; returns its path.
  std::string write(const std::string& name, const std::string& content) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  std::string dir_ = testing::scratchDir("ply_check");
};

const std::string kAsciiHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kAsciiData = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

std::string binaryTriangle(std::uint8_t face_count_byte) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  out.append(3 * 3 * 4, '\0');  // 9 floats, all zero
  out.push_back(static_cast<char>(face_count_byte));
  for (std::int32_t i = 0; i < 3; ++i) {
    const char bytes[4] = {static_cast<char>(i), 0, 0, 0};
    out.append(bytes, 4);
  }
  return out;
}

TEST_F(PlyCheckTest, ValidFilesPass) {
  std::string error;
  EXPECT_TRUE(checkPlyForAssimp(write("a.ply", kAsciiHeader + kAsciiData), error)) << error;
  // "\r\n" line ends, as a Windows tool writes them.
  std::string crlf;
  for (char c : kAsciiHeader + kAsciiData)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_TRUE(checkPlyForAssimp(write("crlf.ply", crlf), error)) << error;
  EXPECT_TRUE(checkPlyForAssimp(write("b.ply", binaryTriangle(3)), error)) << error;
  // Blank lines, which assimp skips, in the header and between instances; comments before and
  // between elements; more values on a line than the element has (assimp reads the first ones).
  const std::string spaced =
      "ply\nformat ascii 1.0\ncomment made by hand\n\nelement vertex 3\nproperty float x\n\n"
      "property float y\nproperty float z\ncomment faces next\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 7\n\n1 0 0\n0 1 0\n\n3 0 1 2\n";
  EXPECT_TRUE(checkPlyForAssimp(write("spaced.ply", spaced), error)) << error;
}

TEST_F(PlyCheckTest, FilesAssimpDoesNotReadAsPlyAreNotLookedAt) {
  std::string error;
  // Not PLY at all, and no "ply" in their first bytes, or an extension assimp reads otherwise.
  EXPECT_TRUE(checkPlyForAssimp(write("a.stl", "ply\nformat ascii 1.0\n"), error));
  EXPECT_TRUE(checkPlyForAssimp(write("a.obj", "ply\nformat ascii 1.0\n"), error));
  EXPECT_TRUE(checkPlyForAssimp(write("a.off", "OFF\n3 1 0\n"), error));
  EXPECT_TRUE(error.empty()) << error;
  // An unknown extension with "ply" up front is what assimp reads as PLY: checked.
  EXPECT_FALSE(checkPlyForAssimp(write("a.mesh", "ply\nformat ascii 1.0\n"), error));
}

struct BadPly {
  const char* name;
  std::string content;
  std::string message;  // after "<path>"
};

class PlyCheckRefusal : public PlyCheckTest, public ::testing::WithParamInterface<BadPly> {};

TEST_P(PlyCheckRefusal, NamesTheFileAndTheLine) {
  std::string error;
  const std::string path = write(std::string(GetParam().name) + ".ply", GetParam().content);
  EXPECT_FALSE(checkPlyForAssimp(path, error));
  EXPECT_EQ(error, path + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Defects, PlyCheckRefusal,
    ::testing::Values(
        BadPly{"no_end_header", "ply\nformat ascii 1.0\nelement vertex 0\n",
               ": not a PLY file: no line \"end_header\" ends its header"},
        BadPly{"lone_carriage_return", "ply\rformat ascii 1.0\nend_header\n",
               ":1: a line break of the PLY file that is not \"\\n\" or \"\\r\\n\" (a lone "
               "carriage return, a form feed or a NUL byte)"},
        BadPly{"end_header_unended", "ply\nformat ascii 1.0\nend_header",
               ": not a PLY file: no line \"end_header\" ends its header"},
        BadPly{"vertex_twice",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement vertex 1\n"
               "property float x\nend_header\n0\n0\n",
               ":5: PLY element 'vertex' declared a second time (first at line 3)"},
        BadPly{"face_and_tristrips",
               "ply\nformat ascii 1.0\nelement face 0\nelement tristrips 0\nend_header\n",
               ":4: PLY elements 'face' and 'tristrips' in one file are not supported"},
        BadPly{"a_billion_vertices",
               "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\n"
               "end_header\n0\n",
               ":3: the PLY data ends after 1 of the 1000000000 instances of element 'vertex'"},
        BadPly{"ascii_list_too_long", kAsciiHeader + "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n",
               ":13: a PLY list of 200 values on a line that has 3"},
        BadPly{"binary_list_too_long", binaryTriangle(200),
               ":7: a list of 200 values in instance 0 of element 'face', more than the data "
               "holds"},
        BadPly{"binary_truncated", binaryTriangle(3).substr(0, binaryTriangle(3).size() - 13),
               ":7: the PLY data ends after 0 of the 1 instances of element 'face'"},
        BadPly{"comment_between_properties",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\ncomment y next\n"
               "property float y\nend_header\n0 0\n",
               ":6: a PLY property line that does not follow its element's line or another "
               "property (assimp would drop it)"},
        BadPly{"unknown_keyword",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproend_header y\n"
               "end_header\n0\n",
               ":5: an unknown PLY header keyword 'proend_header'"},
        BadPly{"end_header_and_more",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header x\n0\n",
               ":5: a PLY 'end_header' line with more after it"},
        BadPly{"camera_before_the_vertices",
               "ply\nformat ascii 1.0\nelement camera 1\nproperty float a\nelement vertex 1\n"
               "property float x\nend_header\n7\n0\n",
               ":3: PLY element 'camera': assimp 5.2 reads only elements vertex, face, tristrips, "
               "edge and material (it would read this one's data as the next element's)"},
        BadPly{"property_twice",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty double x\n"
               "end_header\n0 0\n",
               ":5: PLY property 'x' of element 'vertex' declared a second time"},
        BadPly{"unknown_type",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n0\n",
               ":4: unknown PLY type 'quad'"}),
    [](const ::testing::TestParamInfo<BadPly>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace haystack
