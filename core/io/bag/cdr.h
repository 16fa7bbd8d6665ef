#pragma once
// ROS 2's wire format for the messages of bag_messages.h: OMG CDR (XCDR1)
// with the 4-byte encapsulation header (00 01 = little endian, 00 00 = big
// endian), each primitive aligned to its size counted from just after that
// header, strings as a uint32 length with the terminating NUL, sequences as a
// uint32 count. The decoder checks every length against what is left (IoError
// naming `where`); the encoder writes little endian, as rosbag2 does, and
// serves the tests that write bags of their own.
#include <cstdint>
#include <string>
#include <vector>

#include "io/bag/bag_messages.h"

namespace orchard::bag {

void decodeCdr(const std::vector<std::uint8_t>& bytes, PointCloud2Msg& msg, const std::string& where);
void decodeCdr(const std::vector<std::uint8_t>& bytes, ImageMsg& msg, const std::string& where);
void decodeCdr(const std::vector<std::uint8_t>& bytes, CompressedImageMsg& msg, const std::string& where);
void decodeCdr(const std::vector<std::uint8_t>& bytes, CameraInfoMsg& msg, const std::string& where);
// Only the header's stamp, from a message's first 12 bytes (the
// encapsulation, then sec and nanosec).
std::int64_t cdrStampNs(const std::uint8_t* bytes, std::size_t size, const std::string& where);

std::vector<std::uint8_t> encodeCdr(const PointCloud2Msg& msg);
std::vector<std::uint8_t> encodeCdr(const ImageMsg& msg);
std::vector<std::uint8_t> encodeCdr(const CompressedImageMsg& msg);
std::vector<std::uint8_t> encodeCdr(const CameraInfoMsg& msg);

}  // namespace orchard::bag
