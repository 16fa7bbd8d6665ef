// Checks a screenshot of `orchardlab --screenshot OUT.png PAIR_ref.png`: the
// stereo workbench opened the pair (the file switched the window to it) and
// drew it: the ground-truth mask's outline (blue 40,120,255, exact) and the
// final mask's green tint are on screen. Exit code 0 = pass, for ctest.
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: check_stereo_screenshot IMAGE.png\n");
    return 2;
  }
  const cv::Mat img = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (img.empty()) {
    std::fprintf(stderr, "%s: missing or not an image\n", argv[1]);
    return 1;
  }
  long outline = 0, tinted = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // B G R
      if (p[0] == 255 && p[1] == 120 && p[2] == 40) ++outline;
      // Dark bark under a 35 % green tint: green well above red and blue.
      if (p[1] > p[2] + 40 && p[1] > p[0] + 40 && p[1] > 90 && p[1] < 200) ++tinted;
    }
  std::printf("%s: %ld truth-outline pixels, %ld green-tinted pixels\n", argv[1], outline, tinted);
  if (outline < 100) {
    std::fprintf(stderr, "%s: no ground-truth outline drawn: the stereo pair is not shown\n", argv[1]);
    return 1;
  }
  if (tinted < 1000) {
    std::fprintf(stderr, "%s: no segmented trunk drawn\n", argv[1]);
    return 1;
  }
  return 0;
}
