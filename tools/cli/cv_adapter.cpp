// OpenCV behind a C interface (cv_adapter.h). Every entry point catches
// every exception: OpenCV reports many failures by throwing cv::Exception,
// and std::filesystem and allocation can throw too.
#include "cv_adapter.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace fs = std::filesystem;

struct hsart_cv_source {
    hsart_cv_kind_t kind;
    std::vector<std::string> files; // folder
    size_t next = 0;
    cv::VideoCapture capture;       // video or camera
    cv::Mat rgb;
    unsigned long frame = 0;
};

namespace {

// OpenCV's own log silenced while a video or camera is tried: a file that is no video, or a camera index with
// no device, made it print a page of its backends' warnings before hsart's one line that says what is wrong.
// OPENCV_LOG_LEVEL, when set, is OpenCV's to honour.
class QuietOpen {
  public:
    QuietOpen() : quiet_(std::getenv("OPENCV_LOG_LEVEL") == nullptr)
    {
        if (quiet_) {
            previous_ = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        }
    }
    ~QuietOpen()
    {
        if (quiet_) {
            cv::utils::logging::setLogLevel(previous_);
        }
    }
    QuietOpen(const QuietOpen &) = delete;
    QuietOpen &operator=(const QuietOpen &) = delete;

  private:
    bool quiet_;
    cv::utils::logging::LogLevel previous_ = cv::utils::logging::LOG_LEVEL_WARNING;
};

const char *const image_suffixes[] = {".jpg", ".jpeg", ".png", ".bmp", ".ppm", ".pgm", ".tif", ".tiff", ".webp"};

bool is_image(const fs::path &p)
{
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return (char)std::tolower(c); });
    for (const char *s : image_suffixes) {
        if (ext == s) {
            return true;
        }
    }
    return false;
}

// Natural order, as hsart.dataset.natural_key: digit runs by value, the rest case-insensitively.
bool natural_less(const std::string &a, const std::string &b)
{
    size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        bool da = std::isdigit((unsigned char)a[i]), db = std::isdigit((unsigned char)b[j]);
        if (da && db) {
            size_t i2 = i, j2 = j;
            while (i2 < a.size() && std::isdigit((unsigned char)a[i2])) i2++;
            while (j2 < b.size() && std::isdigit((unsigned char)b[j2])) j2++;
            std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
            na.erase(0, std::min(na.find_first_not_of('0'), na.size() - 1));
            nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size() - 1));
            if (na.size() != nb.size()) return na.size() < nb.size();
            if (na != nb) return na < nb;
            i = i2;
            j = j2;
        } else if (da != db) {
            return da; // a number sorts before text
        } else {
            size_t i2 = i, j2 = j;
            while (i2 < a.size() && !std::isdigit((unsigned char)a[i2])) i2++;
            while (j2 < b.size() && !std::isdigit((unsigned char)b[j2])) j2++;
            std::string ta = a.substr(i, i2 - i), tb = b.substr(j, j2 - j);
            for (auto &c : ta) c = (char)std::tolower((unsigned char)c);
            for (auto &c : tb) c = (char)std::tolower((unsigned char)c);
            if (ta != tb) return ta < tb;
            i = i2;
            j = j2;
        }
    }
    return a.size() - i < b.size() - j;
}

void set_error(char *error, size_t len, const std::string &text)
{
    if (error != nullptr && len > 0) {
        std::snprintf(error, len, "%s", text.c_str());
    }
}

bool all_digits(const char *s)
{
    if (*s == '\0') return false;
    for (; *s; s++) {
        if (!std::isdigit((unsigned char)*s)) return false;
    }
    return true;
}

// Fill frame from a BGR (or grey, or BGRA) Mat.
hsart_cv_status_t deliver(hsart_cv_source *s, const cv::Mat &image, hsart_cv_frame_t *frame)
{
    if (image.empty() || image.depth() != CV_8U) {
        return HSART_CV_ERR_DECODE;
    }
    int code = image.channels() == 1 ? cv::COLOR_GRAY2RGB : image.channels() == 4 ? cv::COLOR_BGRA2RGB
                                                                                    : cv::COLOR_BGR2RGB;
    cv::cvtColor(image, s->rgb, code);
    frame->rgb = s->rgb.data;
    frame->width = (uint32_t)s->rgb.cols;
    frame->height = (uint32_t)s->rgb.rows;
    frame->stride = s->rgb.step[0];
    return HSART_CV_OK;
}

} // namespace

extern "C" hsart_cv_source_t *hsart_cv_open(const char *source, hsart_cv_status_t *status, char *error,
                                            size_t error_len)
{
    hsart_cv_status_t ignored;
    if (status == nullptr) status = &ignored;
    *status = HSART_CV_ERR_OPEN;
    if (source == nullptr) {
        set_error(error, error_len, "no source given");
        return nullptr;
    }
    try {
        std::error_code ec;
        fs::path path(source);
        auto *s = new hsart_cv_source();
        if (fs::is_directory(path, ec)) {
            if (fs::is_directory(path / "images", ec)) {
                path /= "images";
            }
            s->kind = HSART_CV_FOLDER;
            // Every entry an image's name, as hsart.dataset lists them: one that is no regular file (a link
            // to nothing, a FIFO, a folder) is a frame that cannot be decoded, reported when it is read.
            for (const auto &entry : fs::directory_iterator(path)) {
                if (is_image(entry.path())) {
                    s->files.push_back(entry.path().string());
                }
            }
            std::sort(s->files.begin(), s->files.end(), [](const std::string &a, const std::string &b) {
                return natural_less(fs::path(a).filename().string(), fs::path(b).filename().string());
            });
            if (s->files.empty()) {
                delete s;
                *status = HSART_CV_ERR_EMPTY;
                set_error(error, error_len, std::string(path.string()) + ": folder holds no image file");
                return nullptr;
            }
        } else if (fs::exists(path, ec)) {
            s->kind = HSART_CV_VIDEO;
            QuietOpen quiet;
            if (!s->capture.open(path.string())) {
                delete s;
                set_error(error, error_len, std::string(source) + ": OpenCV cannot open this video");
                return nullptr;
            }
        } else if (all_digits(source)) {
            s->kind = HSART_CV_CAMERA;
            QuietOpen quiet;
            if (!s->capture.open(std::atoi(source))) {
                delete s;
                set_error(error, error_len, std::string("camera ") + source + ": cannot be opened");
                return nullptr;
            }
        } else {
            delete s;
            set_error(error, error_len, std::string(source) + ": no such file, folder or camera");
            return nullptr;
        }
        *status = HSART_CV_OK;
        return s;
    } catch (const std::exception &e) {
        *status = HSART_CV_ERR_INTERNAL;
        set_error(error, error_len, std::string(source) + ": " + e.what());
    } catch (...) {
        *status = HSART_CV_ERR_INTERNAL;
        set_error(error, error_len, std::string(source) + ": unknown error");
    }
    return nullptr;
}

extern "C" hsart_cv_kind_t hsart_cv_kind(const hsart_cv_source_t *source)
{
    return source->kind;
}

extern "C" size_t hsart_cv_count(const hsart_cv_source_t *source)
{
    return source->files.size();
}

extern "C" hsart_cv_status_t hsart_cv_read(hsart_cv_source_t *s, hsart_cv_frame_t *frame)
{
    if (s == nullptr || frame == nullptr) {
        return HSART_CV_ERR_INTERNAL;
    }
    try {
        std::memset(frame, 0, sizeof *frame);
        if (s->kind == HSART_CV_FOLDER) {
            if (s->next >= s->files.size()) {
                return HSART_CV_END;
            }
            const std::string &file = s->files[s->next++];
            std::error_code ec;
            std::snprintf(frame->name, sizeof frame->name, "%s", fs::path(file).filename().string().c_str());
            if (!fs::is_regular_file(file, ec)) {
                return HSART_CV_ERR_DECODE; // not read: a FIFO would block, a folder or a broken link has no image
            }
            return deliver(s, cv::imread(file, cv::IMREAD_COLOR), frame);
        }
        cv::Mat image;
        std::snprintf(frame->name, sizeof frame->name, "frame %lu", s->frame++);
        if (!s->capture.read(image)) {
            return HSART_CV_END;
        }
        return deliver(s, image, frame);
    } catch (const cv::Exception &) {
        return HSART_CV_ERR_DECODE; // OpenCV's decoders throw on some corrupt data
    } catch (...) {
        return HSART_CV_ERR_INTERNAL;
    }
}

extern "C" void hsart_cv_close(hsart_cv_source_t *source)
{
    try {
        delete source;
    } catch (...) {
    }
}

extern "C" hsart_cv_status_t hsart_cv_decode_file(const char *path, uint8_t **rgb, uint32_t *width, uint32_t *height)
{
    if (path == nullptr || rgb == nullptr || width == nullptr || height == nullptr) {
        return HSART_CV_ERR_INTERNAL;
    }
    *rgb = nullptr;
    try {
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) {
            return HSART_CV_ERR_OPEN;
        }
        cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR), out;
        if (bgr.empty()) {
            return HSART_CV_ERR_DECODE;
        }
        cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
        size_t bytes = (size_t)out.cols * (size_t)out.rows * 3u;
        *rgb = static_cast<uint8_t *>(std::malloc(bytes));
        if (*rgb == nullptr) {
            return HSART_CV_ERR_INTERNAL;
        }
        for (int y = 0; y < out.rows; y++) {
            std::memcpy(*rgb + (size_t)y * out.cols * 3u, out.ptr(y), (size_t)out.cols * 3u);
        }
        *width = (uint32_t)out.cols;
        *height = (uint32_t)out.rows;
        return HSART_CV_OK;
    } catch (const cv::Exception &) {
        std::free(*rgb);
        *rgb = nullptr;
        return HSART_CV_ERR_DECODE;
    } catch (...) {
        std::free(*rgb);
        *rgb = nullptr;
        return HSART_CV_ERR_INTERNAL;
    }
}

extern "C" void hsart_cv_free(uint8_t *rgb)
{
    std::free(rgb);
}
