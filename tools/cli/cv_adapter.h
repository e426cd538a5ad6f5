/**
 * @file cv_adapter.h
 * @brief The C-callable face of OpenCV for the hsart tool: frame sources
 *        (an image folder, a video file, a camera) and image decoding, all
 *        delivered as packed RGB888. Implemented in C++ (cv_adapter.cpp);
 *        every OpenCV call is wrapped in try/catch, so no exception crosses
 *        into C. Nothing of OpenCV reaches the hsart library itself.
 */
#ifndef HSART_CV_ADAPTER_H
#define HSART_CV_ADAPTER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum hsart_cv_status {
    HSART_CV_OK = 0,
    HSART_CV_END = 1,          /**< no more frames */
    HSART_CV_ERR_OPEN = -1,    /**< the source does not exist or cannot be opened */
    HSART_CV_ERR_EMPTY = -2,   /**< a folder with no image file */
    HSART_CV_ERR_DECODE = -3,  /**< this frame cannot be decoded; the next read goes on */
    HSART_CV_ERR_INTERNAL = -4 /**< OpenCV threw, or memory ran out */
} hsart_cv_status_t;

/** A decoded frame: packed RGB888 rows, owned by the adapter. */
typedef struct hsart_cv_frame {
    const uint8_t *rgb; /**< valid until the next read or close */
    uint32_t width;
    uint32_t height;
    size_t stride;     /**< bytes per row, >= 3 * width */
    char name[512];    /**< file name for a folder, "frame N" for video and cameras */
} hsart_cv_frame_t;

typedef struct hsart_cv_source hsart_cv_source_t;

/** Kinds of source, for messages. */
typedef enum hsart_cv_kind { HSART_CV_FOLDER, HSART_CV_VIDEO, HSART_CV_CAMERA } hsart_cv_kind_t;

/**
 * @brief Open a frame source: a folder of images (its images/ subfolder when
 *        it has one, as a dataset does; natural order: 2 before 10), a video
 *        file, or a camera index ("0").
 * @param error out: a message when the result is NULL (error_len bytes)
 * @param status out: why it failed (HSART_CV_ERR_OPEN, _EMPTY, _INTERNAL)
 * @return the source, or NULL
 */
hsart_cv_source_t *hsart_cv_open(const char *source, hsart_cv_status_t *status, char *error, size_t error_len);

/** @brief Kind and frame count (folders; 0 when unknown). */
hsart_cv_kind_t hsart_cv_kind(const hsart_cv_source_t *source);
size_t hsart_cv_count(const hsart_cv_source_t *source);

/**
 * @brief The next frame. HSART_CV_OK fills frame; HSART_CV_END at the end;
 *        HSART_CV_ERR_DECODE names the unreadable frame in frame->name and
 *        the source stays usable.
 */
hsart_cv_status_t hsart_cv_read(hsart_cv_source_t *source, hsart_cv_frame_t *frame);

/** @brief Close and free (NULL is allowed). */
void hsart_cv_close(hsart_cv_source_t *source);

/**
 * @brief Decode one image file to packed RGB888.
 * @param rgb out: malloc'ed pixels (free with hsart_cv_free), 3 * width * height bytes
 */
hsart_cv_status_t hsart_cv_decode_file(const char *path, uint8_t **rgb, uint32_t *width, uint32_t *height);
void hsart_cv_free(uint8_t *rgb);

#ifdef __cplusplus
}
#endif

#endif /* HSART_CV_ADAPTER_H */
