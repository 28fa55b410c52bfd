// Data fields: every type reads from the attribute syntax, prints back, and reads back equal;
// malformed text is rejected with a message that says what was expected and what was given.

#include <gtest/gtest.h>

#include "framework/component.h"
#include "framework/data.h"

namespace haystack {

enum class Method { kSmall, kLarge, kPolar };
template <>
struct EnumNames<Method> {
  static constexpr std::array<std::pair<std::string_view, Method>, 3> kValues{
      {{"small", Method::kSmall}, {"large", Method::kLarge}, {"polar", Method::kPolar}}};
};

namespace {

class Holder : public Component {
 public:
  Data<double> number{this, "number", 1.5, "Pa", "a number"};
  Data<double> positive{this, "positive", 1.0, "Pa", "a positive number", check::positiveNumber};
  Data<int> integer{this, "integer", -3, "1", "an integer"};
  Data<Index> index{this, "index", 7, "", "an index"};
  Data<bool> flag{this, "flag", false, "", "a flag"};
  Data<std::string> text{this, "text", "abc", "", "a string"};
  Data<Vec3> vec3{this, "vec3", Vec3(1, 2, 3), "m", "a point"};
  Data<Vec6> vec6{this, "vec6", Vec6::Zero(), "N", "a wrench"};
  Data<Rigid3> rigid{this, "rigid", Rigid3{}, "m", "a pose"};
  Data<std::vector<double>> numbers{this, "numbers", {}, "", "numbers"};
  Data<std::vector<Index>> indices{this, "indices", {}, "", "indices"};
  Data<std::vector<Vec3>> points{this, "points", {}, "m", "points"};
  Data<std::vector<Vec6>> wrenches{this, "wrenches", {}, "N", "wrenches"};
  Data<std::vector<Edge>> edges{this, "edges", {}, "", "edges"};
  Data<std::vector<Triangle>> triangles{this, "triangles", {}, "", "triangles"};
  Data<std::vector<Tetrahedron>> tetrahedra{this, "tetrahedra", {}, "", "tetrahedra"};
  Data<std::vector<Rigid3>> poses{this, "poses", {}, "m", "poses"};
  Data<std::vector<std::string>> words{this, "words", {}, "", "words"};
  Data<Method> method{this, "method", Method::kLarge, "", "an enum"};
};

/// Reads `text` into the field, prints it, reads the print into a fresh holder's field and
/// checks that the two print the same (and that printing is stable).
void expectRoundTrip(const std::string& field, const std::string& text) {
  Holder a, b;
  std::string error;
  ASSERT_TRUE(a.findField(field)->read(text, error)) << field << ": " << error;
  const std::string printed = a.findField(field)->print();
  ASSERT_TRUE(b.findField(field)->read(printed, error)) << field << ": " << error;
  EXPECT_EQ(b.findField(field)->print(), printed) << field;
}

TEST(DataTest, EveryTypeRoundTrips) {
  expectRoundTrip("number", "0.1");
  expectRoundTrip("number", "-1e-300");
  expectRoundTrip("number", "+3.25");
  expectRoundTrip("positive", "7.5e3");
  expectRoundTrip("integer", "-42");
  expectRoundTrip("index", "4000000000");
  expectRoundTrip("flag", "true");
  expectRoundTrip("flag", "0");
  expectRoundTrip("text", "liver mesh.msh");
  expectRoundTrip("vec3", "0 -9.81 0");
  expectRoundTrip("vec6", "1 2 3 4 5 6");
  expectRoundTrip("rigid", "1 2 3 0 0 0.7071067811865476 0.7071067811865476");
  expectRoundTrip("numbers", "1 2.5 -3e-7");
  expectRoundTrip("numbers", "");
  expectRoundTrip("indices", "0 1 2 10");
  expectRoundTrip("points", "0 0 0  1 0 0\n 0 1 0");
  expectRoundTrip("wrenches", "1 2 3 4 5 6 7 8 9 10 11 12");
  expectRoundTrip("edges", "0 1 1 2");
  expectRoundTrip("triangles", "0 1 2 2 3 0");
  expectRoundTrip("tetrahedra", "0 1 2 3 1 2 3 4");
  expectRoundTrip("poses", "0 0 0 0 0 0 1  1 1 1 1 0 0 0");
  expectRoundTrip("words", "a bb ccc");
  expectRoundTrip("method", "polar");
}

TEST(DataTest, DoublesPrintExactly) {
  Holder h;
  std::string error;
  const double value = 0.1 + 0.2;  // not representable in few digits
  h.number.setValue(value);
  Holder g;
  ASSERT_TRUE(g.number.read(h.number.print(), error));
  EXPECT_EQ(*g.number, value);
}

TEST(DataTest, ParsedValuesAreRight) {
  Holder h;
  std::string error;
  ASSERT_TRUE(h.points.read("0 0 0 1 2 3", error));
  ASSERT_EQ(h.points->size(), 2u);
  EXPECT_EQ((*h.points)[1], Vec3(1, 2, 3));
  ASSERT_TRUE(h.tetrahedra.read("0 1 2 3", error));
  EXPECT_EQ((*h.tetrahedra)[0], (Tetrahedron{0, 1, 2, 3}));
  ASSERT_TRUE(h.rigid.read("1 2 3 0 0 1 0", error));
  EXPECT_EQ(h.rigid->center, Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(h.rigid->orientation.z(), 1.0);
  ASSERT_TRUE(h.method.read("small", error));
  EXPECT_EQ(*h.method, Method::kSmall);
  ASSERT_TRUE(h.flag.read("1", error));
  EXPECT_TRUE(*h.flag);
}

struct Malformed {
  const char* field;
  const char* text;
  const char* message;
};

TEST(DataTest, MalformedTextIsRejectedWithAClearMessage) {
  const Malformed cases[] = {
      {"number", "abc", "expected a number, got \"abc\""},
      {"number", "1 2", "expected a number, got \"1 2\""},
      {"number", "", "expected a number, got \"\""},
      {"number", "nan", "expected a number, got \"nan\""},
      {"positive", "-3", "expected a positive number, got \"-3\""},
      {"positive", "0", "expected a positive number, got \"0\""},
      {"integer", "1.5", "expected an integer, got \"1.5\""},
      {"index", "-1", "expected a non-negative integer, got \"-1\""},
      {"flag", "yes", "expected a boolean (0, 1, true or false), got \"yes\""},
      {"vec3", "1 2", "expected 3 numbers (x y z), got 2 numbers in \"1 2\""},
      {"vec3", "1 2 x", "expected a number, got \"x\" (entry 3)"},
      {"rigid", "0 0 0 0 0 0 2", "expected a unit quaternion qx qy qz qw, got one of norm 2"},
      {"numbers", "1 two 3", "expected a number, got \"two\" (entry 2)"},
      {"indices", "0 1 -2", "expected a non-negative integer, got \"-2\" (entry 3)"},
      {"points", "0 0 0 1 0", "expected a multiple of 3 numbers (3 per entry), got 5 numbers"},
      {"edges", "0 1 2", "expected a multiple of 2 indices (2 per element), got 3 indices"},
      {"triangles", "0 1 2 3", "expected a multiple of 3 indices (3 per element), got 4 indices"},
      {"tetrahedra", "0 1 2 3 4",
       "expected a multiple of 4 indices (4 per element), got 5 indices"},
      {"poses", "0 0 0 0 0 0", "expected a multiple of 7 numbers (x y z qx qy qz qw per pose)"},
      {"method", "lage",
       "expected one of small, large, polar, got \"lage\" (did you mean \"large\"?)"},
      {"method", "quadratic", "expected one of small, large, polar, got \"quadratic\""},
  };
  for (const auto& c : cases) {
    Holder h;
    const std::string before = h.findField(c.field)->print();
    std::string error;
    EXPECT_FALSE(h.findField(c.field)->read(c.text, error)) << c.field << " <- " << c.text;
    EXPECT_NE(error.find(c.message), std::string::npos)
        << c.field << " <- \"" << c.text << "\": got message: " << error;
    EXPECT_EQ(h.findField(c.field)->print(), before) << "a rejected value changed the field";
    EXPECT_FALSE(h.findField(c.field)->isSet());
  }
}

TEST(DataTest, FieldsKnowTheirUnitHelpAndDefault) {
  Holder h;
  EXPECT_EQ(h.number.unit(), "Pa");
  EXPECT_EQ(h.number.help(), "a number");
  EXPECT_EQ(h.vec3.defaultText(), "1 2 3");
  EXPECT_EQ(h.method.defaultText(), "large");
  EXPECT_FALSE(h.number.isSet());
  h.number.setValue(2);
  EXPECT_TRUE(h.number.isSet());
}

TEST(DataTest, ValuesAreSharedUntilWritten) {
  Holder a, b;
  std::string error;
  ASSERT_TRUE(a.points.read("1 2 3 4 5 6", error));
  b.points.setParent(&a.points, "@a.points");
  ASSERT_TRUE(b.points.pullFromParent(error));
  EXPECT_EQ(a.points.shared().get(), b.points.shared().get());
  b.points.edit()[0] = Vec3(9, 9, 9);  // copy on write: a keeps its value
  EXPECT_NE(a.points.shared().get(), b.points.shared().get());
  EXPECT_EQ((*a.points)[0], Vec3(1, 2, 3));
  EXPECT_EQ((*b.points)[0], Vec3(9, 9, 9));
}

TEST(DataTest, LinkingChecksTypes) {
  Holder a, b;
  EXPECT_TRUE(b.points.canLinkFrom(a.points));
  EXPECT_FALSE(b.points.canLinkFrom(a.number));
  EXPECT_FALSE(b.indices.canLinkFrom(a.numbers));
}

}  // namespace
}  // namespace haystack
