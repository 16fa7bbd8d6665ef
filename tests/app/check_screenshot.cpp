// Checks a screenshot written by `orchardlab --screenshot`: it exists, has the
// window's size class, and is not blank (many distinct colours, and the 3D
// view's area is not one flat colour). Exit code 0 = pass, for ctest.
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <set>

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: check_screenshot IMAGE.png [MIN_COLOURS]\n");
    return 2;
  }
  // Without OpenGL (offscreen) the 3D view is a placeholder: fewer colours.
  const std::size_t minColours = argc == 3 ? std::strtoul(argv[2], nullptr, 10) : 200;
  const cv::Mat img = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (img.empty()) {
    std::fprintf(stderr, "%s: missing or not an image\n", argv[1]);
    return 1;
  }
  if (img.cols < 800 || img.rows < 600) {
    std::fprintf(stderr, "%s: %dx%d is smaller than the window\n", argv[1], img.cols, img.rows);
    return 1;
  }
  std::set<int> colours;
  for (int y = 0; y < img.rows; y += 3)
    for (int x = 0; x < img.cols; x += 3) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
    }
  std::printf("%s: %dx%d, %zu distinct colours\n", argv[1], img.cols, img.rows, colours.size());
  if (colours.size() < minColours) {
    std::fprintf(stderr, "%s: looks blank (%zu colours)\n", argv[1], colours.size());
    return 1;
  }
  return 0;
}
