// The one translation unit of detectors/ (outside fcnn/) that uses OpenCV types.
#include "opencv_adapter.hpp"

#include <opencv2/imgproc.hpp>

namespace lb::opencv_adapter {
namespace {

// Opening by a structuring element with the erosion anchored at a and the dilation at the
// reflected anchor (k - 1 - a): a true opening for even sizes too.
cv::Mat open_by(const cv::Mat& src, const cv::Mat& element) {
  cv::Mat eroded, opened;
  cv::erode(src, eroded, element, cv::Point(0, 0), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(eroded, opened, element, cv::Point(element.cols - 1, element.rows - 1), 1,
             cv::BORDER_CONSTANT, cv::Scalar(0));
  return opened;
}

cv::Mat close_by(const cv::Mat& src, const cv::Mat& element) {
  cv::Mat dilated, closed;
  cv::dilate(src, dilated, element, cv::Point(0, 0), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(dilated, closed, element, cv::Point(element.cols - 1, element.rows - 1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return closed;
}

}  // namespace

void open_close(std::vector<std::uint8_t>& mask, int rows, int cols, int opening_size_cells,
                int closing_size_cells) {
  if (rows <= 0 || cols <= 0) return;
  cv::Mat img(rows, cols, CV_8UC1, mask.data());  // wraps, no copy
  cv::Mat work = img.clone();
  if (opening_size_cells > 1) {
    // Lines of k cells along x, y and both diagonals: a cell survives when it lies on any.
    const int k = opening_size_cells;
    cv::Mat diag = cv::Mat::eye(k, k, CV_8UC1), anti;
    cv::flip(diag, anti, 1);
    cv::Mat opened = cv::Mat::zeros(work.size(), CV_8UC1);
    for (const cv::Mat& line :
         {cv::Mat(cv::Mat::ones(1, k, CV_8UC1)), cv::Mat(cv::Mat::ones(k, 1, CV_8UC1)), diag, anti})
      cv::bitwise_or(opened, open_by(work, line), opened);
    work = opened;
  }
  if (closing_size_cells > 1) {
    const cv::Mat square = cv::Mat::ones(closing_size_cells, closing_size_cells, CV_8UC1);
    work = close_by(work, square);
  }
  work.copyTo(img);
}

std::vector<GridComponent> connected_components(const std::vector<std::uint8_t>& mask, int rows,
                                                int cols, std::vector<int>& labels) {
  std::vector<GridComponent> out;
  if (rows <= 0 || cols <= 0) return out;
  labels.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  const cv::Mat img(rows, cols, CV_8UC1, const_cast<std::uint8_t*>(mask.data()));
  cv::Mat label_img(rows, cols, CV_32SC1, labels.data());  // written in place, no copy
  cv::Mat stats, centroids;
  const int n =
      cv::connectedComponentsWithStats(img, label_img, stats, centroids, 8, CV_32S, cv::CCL_WU);
  out.reserve(static_cast<std::size_t>(std::max(n - 1, 0)));
  for (int k = 1; k < n; ++k) {
    GridComponent c;
    c.col_min = stats.at<int>(k, cv::CC_STAT_LEFT);
    c.row_min = stats.at<int>(k, cv::CC_STAT_TOP);
    c.cols = stats.at<int>(k, cv::CC_STAT_WIDTH);
    c.rows = stats.at<int>(k, cv::CC_STAT_HEIGHT);
    c.area_cells = stats.at<int>(k, cv::CC_STAT_AREA);
    out.push_back(c);
  }
  return out;
}

}  // namespace lb::opencv_adapter
