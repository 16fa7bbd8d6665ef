// framework/xml_shape: what reaches OpenCV's XML parser is well-formed XML;
// anything else is one IoError naming the file, what is wrong and where.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "framework/errors.h"
#include "framework/xml_shape.h"
#include "rgbd/rgbd_io.h"

using namespace orchard;
namespace fs = std::filesystem;

namespace {

// The message of the refusal, or "" when the text was accepted.
std::string refusal(const std::string& text) {
  try {
    requireXmlShape(text, "cam.xml");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

const char* kOpenCv =
    "<?xml version=\"1.0\"?>\n<opencv_storage>\n<camera_matrix type_id=\"opencv-matrix\">\n  <rows>3</rows>\n"
    "  <cols>3</cols>\n  <dt>d</dt>\n  <data>\n    600. 0. 320. 0. 601. 240. 0. 0. 1.</data></camera_matrix>\n"
    "<image_width>640</image_width>\n<image_height>480</image_height>\n</opencv_storage>\n";

}  // namespace

TEST(XmlShape, AcceptsWhatCalibrationWritersMake) {
  EXPECT_EQ(refusal(kOpenCv), "");
  // The PCL grabber's two top-level sections, tabs, an encoding.
  EXPECT_EQ(refusal("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<rgb>\n\t<focal_length_x>525</focal_length_x>\n"
                    "</rgb>\n<depth>\n\t<z_multiplication_factor>0.001</z_multiplication_factor>\n</depth>\n"),
            "");
  // A byte order mark, comments, single quotes, an empty element, entities.
  EXPECT_EQ(refusal("\xEF\xBB\xBF<!-- written by hand -->\n<opencv_storage a='1' b = \"x &amp; y\">"
                    "<name>&quot;left&quot; &#35;2 &#x41;</name><empty/><e x=\"1\" /></opencv_storage>\n<!-- end -->"),
            "");
}

TEST(XmlShape, RefusesMalformedTextNamingWhatAndWhere) {
  const struct {
    std::string text, says;
  } bad[] = {
      // What OpenCV 4.6 read through a null pointer on (fuzz_intrinsics_xml).
      {"<?xml rveison=\"1.0\"?>\n<opencv_storage>\n<camera_matrix type_id=\"opencv-ma...x\">%\n  <rowsYAML version=",
       "an attribute value without quotes"},
      {"<opencv_storage><rows>3</rows>", "<opencv_storage> never closed at offset 0"},
      {"<a><b></a></b>", "</a> where <b> is open"},
      {"<a></a></a>", "</a> closes no element"},
      {"<a b=\"1>x</a>", "'<' in an attribute value"},
      {"<a b=\"1\"c=\"2\"></a>", "no space before an attribute"},
      {"<a b></a>", "an attribute without '='"},
      {"<a", "a tag never closed"},
      {"<a>x</a", "an end tag never closed"},
      {"<a>x</a> y", "text outside every element"},
      {"<!DOCTYPE a><a/>", "DOCTYPE or CDATA"},
      {"<a><![CDATA[x]]></a>", "DOCTYPE or CDATA"},
      {"<a>&nbsp;</a>", "unknown entity '&nbsp;'"},
      {"<a>fish & chips</a>", "an '&' that starts no entity"},
      {"<a><!-- open</a>", "a comment never closed"},
      {"<?xml version=\"1.0\"", "a processing instruction never closed"},
      {"<1a/>", "no name for an element"},
      {"  \n", "no element"},
  };
  for (const auto& b : bad) {
    const std::string what = refusal(b.text);
    EXPECT_NE(what.find("cam.xml"), std::string::npos) << b.text;
    EXPECT_NE(what.find("not well-formed XML: " + b.says), std::string::npos) << b.text << " -> " << what;
  }
  std::string deep;
  for (int i = 0; i < 65; ++i) deep += "<a>";
  for (int i = 0; i < 65; ++i) deep += "</a>";
  EXPECT_NE(refusal(deep).find("nested deeper than 64"), std::string::npos);
  deep.erase(0, 3);
  deep.erase(deep.size() - 4);
  EXPECT_EQ(refusal(deep), "") << "64 levels are allowed";
}

// The file the fuzzer found, as a user would pass it: one error, no crash.
TEST(XmlShape, TheIntrinsicsReaderRefusesTheFileThatCrashedOpenCv) {
  const fs::path dir = fs::temp_directory_path() / ("orchard_xml_shape_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "cam.intrinsics.xml").string();
  std::ofstream(path, std::ios::binary)
      << "<?xml rveison=\"1.0\"?>\n<opencv_storage>\n<camera_matrix type_id=\"opencv-ma...x\">%\n  <rowsYAML version=";
  try {
    loadIntrinsics(path);
    FAIL() << "accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not well-formed XML"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::binary) << kOpenCv;
  EXPECT_DOUBLE_EQ(loadIntrinsics(path).fx, 600);
  fs::remove_all(dir);
}
