#pragma once
// A strict look at an XML text's syntax before OpenCV's FileStorage parses
// it: OpenCV 4.6's XML parser reads through a null pointer on text that ends
// inside a tag (found by fuzz_intrinsics_xml: `<rowsYAML version=` at the end
// of the file), so a calibration that is not well-formed XML must be refused
// here, with one error naming the file and the offset.
//
// Accepted: a declaration and processing instructions (`<? ... ?>`),
// comments, elements with quoted attributes, text with the five named
// entities and character references, and several top-level elements (the
// PCL grabber writes two). Refused: a tag, comment or attribute left open,
// an end tag that does not close the open element, an element left open at
// the end, text outside every element, DOCTYPE and CDATA (no calibration
// writer makes them), and nesting deeper than maxDepth.
#include <string>

namespace orchard {

// Throws IoError(path, "not well-formed XML: ... at offset N").
void requireXmlShape(const std::string& text, const std::string& path, int maxDepth = 64);

}  // namespace orchard
