/**
 * @file dataset_meta.h
 * @brief What `hsart run` reads of a dataset folder's dataset.json
 *        (docs/contract.md section 8): its exclusion_frames, so that a run
 *        over a dataset with no option given decides as `hsart.eval` does.
 */
#ifndef HSART_CLI_DATASET_META_H
#define HSART_CLI_DATASET_META_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/** Largest exclusion_frames a dataset.json may give: the tracker's bound, 2^31 frames. */
#define CLI_MAX_EXCLUSION (1ul << 31)

/** Largest dataset.json read, in bytes: a file of metadata, not of data. */
#define CLI_MAX_META_BYTES (1ul << 20)

typedef enum cli_meta_status {
    CLI_META_ABSENT = 0, /**< no dataset.json in the folder, or it has no exclusion_frames */
    CLI_META_FOUND = 1,  /**< *exclusion_frames is the file's */
    CLI_META_BAD = -1    /**< the file cannot be read, is not a JSON object, or its exclusion_frames is not
                              an integer in [0, CLI_MAX_EXCLUSION]: error names the file and the fault */
} cli_meta_status_t;

/**
 * The exclusion_frames of a dataset.json's bytes.
 *
 * They must be UTF-8 and one JSON object (RFC 8259, and NaN, Infinity and -Infinity as numbers, as
 * Python's json module reads them), nested at most 64 deep, with no integer of more than 4300 digits
 * (Python's own bound). Of its top-level members (when a key repeats, the last one counts),
 * exclusion_frames must be an integer written without fraction or exponent, and gt_radius_m a finite
 * number >= 0 (which hsart run does not use, but hsart.dataset refuses otherwise). A fault's message
 * gives its line and column.
 *
 * @param data, len        the file's bytes (need not end in a NUL)
 * @param exclusion_frames set only on CLI_META_FOUND
 * @param fault            receives what is wrong on CLI_META_BAD (may be NULL)
 * @param fault_len        bytes of fault
 */
cli_meta_status_t cli_meta_exclusion(const char *data, size_t len, uint32_t *exclusion_frames, char *fault,
                                     size_t fault_len);

/**
 * The exclusion_frames of folder/dataset.json (cli_meta_exclusion over the file, which must be a regular
 * file of at most CLI_MAX_META_BYTES). CLI_META_ABSENT when the folder holds no images/ folder (it is no
 * dataset folder, as hsart.dataset requires images/) or no dataset.json.
 *
 * @param folder           any path; a dataset folder is one that holds images/
 * @param exclusion_frames set only on CLI_META_FOUND
 * @param error            receives the file's path and what is wrong on CLI_META_BAD
 * @param error_len        bytes of error, at least 1
 */
cli_meta_status_t cli_dataset_exclusion(const char *folder, uint32_t *exclusion_frames, char *error,
                                        size_t error_len);

/**
 * Open path for reading if it is a regular file, judged on the file opened (no check before the open that
 * a FIFO swapped in after it could pass: the open does not block).
 *
 * @param path the file
 * @return the stream, or NULL with errno set: the open's or fstat's fault, or 0 when the path is there but
 *         is no regular file (a folder, a FIFO, a device)
 */
FILE *cli_open_regular(const char *path);

#endif /* HSART_CLI_DATASET_META_H */
