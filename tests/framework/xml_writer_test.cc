// The XML writer of the files Haystack writes: nesting and indentation, escaped attribute values,
// comments that stay comments, character data; what it writes reads back with the same
// attributes through the XML parser the scene loader uses.

#include "framework/xml_writer.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <sstream>

namespace haystack {
namespace {

TEST(XmlWriterTest, NestsElementsTwoSpacesALevel) {
  std::ostringstream out;
  {
    XmlWriter xml(out);
    xml.comment("a series");
    xml.open("VTKFile", {{"type", "Collection"}, {"version", "0.1"}});
    xml.open("Collection");
    xml.element("DataSet", {{"timestep", "0.04"}, {"file", "a_1.vtu"}});
    xml.close();
    xml.open("Values");
    xml.text() << "1 2 3\n";
    xml.close();
    xml.close();
  }
  EXPECT_EQ(out.str(),
            "<?xml version=\"1.0\"?>\n"
            "<!-- a series -->\n"
            "<VTKFile type=\"Collection\" version=\"0.1\">\n"
            "  <Collection>\n"
            "    <DataSet timestep=\"0.04\" file=\"a_1.vtu\"/>\n"
            "  </Collection>\n"
            "  <Values>\n"
            "    1 2 3\n"
            "  </Values>\n"
            "</VTKFile>\n");
}

TEST(XmlWriterTest, AttributeValuesAreEscapedAndReadBackAsGiven) {
  const std::string awkward = "R&D <liver> \"left\" lobe's";
  std::ostringstream out;
  {
    XmlWriter xml(out);
    xml.element("DataSet", {{"file", awkward}, {"group", ""}});
  }
  EXPECT_EQ(xmlEscaped(awkward), "R&amp;D &lt;liver&gt; &quot;left&quot; lobe's");
  tinyxml2::XMLDocument document;
  ASSERT_EQ(document.Parse(out.str().c_str()), tinyxml2::XML_SUCCESS) << out.str();
  const tinyxml2::XMLElement* element = document.FirstChildElement("DataSet");
  ASSERT_NE(element, nullptr);
  EXPECT_EQ(std::string(element->Attribute("file")), awkward);
  EXPECT_EQ(std::string(element->Attribute("group")), "");
}

TEST(XmlWriterTest, ADoubleHyphenCannotEndAComment) {
  std::ostringstream out;
  {
    XmlWriter xml(out);
    xml.comment("state --> written");
    xml.element("Empty");
  }
  EXPECT_NE(out.str().find("<!-- state - -> written -->"), std::string::npos) << out.str();
  tinyxml2::XMLDocument document;
  ASSERT_EQ(document.Parse(out.str().c_str()), tinyxml2::XML_SUCCESS) << out.str();
  EXPECT_NE(document.FirstChildElement("Empty"), nullptr) << "the element is not in the comment";
}

}  // namespace
}  // namespace haystack
