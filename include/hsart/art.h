/**
 * @file art.h
 * @brief The visual memory: a Fuzzy ART network whose committed output
 *        neurons are view cells (docs/contract.md section 4).
 *
 * Incremental, unsupervised and online: a descriptor that resonates with no
 * cell commits a new one; a cell that resonates again is a revisited place.
 * Integer only, no allocation, no global state: the caller owns the instance
 * and its two buffers, so two memories can run in two threads.
 *
 * Formats
 * - Descriptor elements a_i and weights are unorm16 (v stands for v / 65535).
 * - The input is complement coded, I = (a, 65535 - a), never stored:
 *   |I| = dim * 65535 for every input.
 * - Cell j's weights w_j are 2 * dim elements at weights + j * 2 * dim: the
 *   first dim pair with a, the next dim with 65535 - a.
 *
 * Narrower weights: with weight_bits 8 the descriptors the memory takes and
 * its weights are unorm8 (v stands for v / 255; hsart_art_narrow rounds a
 * unorm16 descriptor to it), I = (a8, 255 - a8), and cell j's 2 * dim weights
 * are bytes at (uint8_t *)weights + j * 2 * dim: half the RAM, flash and
 * bytes read per cell. Every rule below then reads S_j = 257 * S8_j and
 * |w_j| = 257 * |w8_j|, the 8-bit sums in unorm16 units, so the results,
 * scores and thresholds keep their meaning and ranges
 * (docs/contract.md section 4.6). Such a memory takes its descriptors through
 * hsart_art_present8 and hsart_art_present_scores8.
 *
 * A memory may start from a taught map (map.h): its first map_cells cells
 * keep their weights in read-only memory (a memory blob in flash, used in
 * place) and the cells learned since are in the weights buffer, cell j at
 * weights + (j - map_cells) * 2 * dim. Map cells recognise and win like any
 * cell (their metadata is in the cells buffer and advances) but never
 * learn: their weights stay as taught.
 */
#ifndef HSART_ART_H
#define HSART_ART_H

#include "hsart/api.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hsart/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Largest descriptor length. A match S_j and a weight sum |w_j| are sums of
 * 2 * dim unorm16 values, below 2 * 32768 * 65535 < 2^32: they fit uint32_t,
 * and the choice comparison S_a * (alpha + |w_b|) fits uint64_t.
 */
#define HSART_ART_MAX_DIM 32768u
/** Largest capacity, so that a cell index fits int32_t. */
#define HSART_ART_MAX_CAPACITY 0x7FFFFFFFu
/** hsart_art_result_t.cell when no cell resonated. */
#define HSART_ART_NO_CELL (-1)

/**
 * Elements (uint16_t) of the weight buffer for static arrays; 0 when dim or
 * capacity is out of range or the length overflows size_t (a zero-length
 * array is not valid ISO C). Evaluates its arguments more than once.
 */
#define HSART_ART_WEIGHTS_LENGTH(dim, capacity)                                              \
    (((dim) >= 1u && (dim) <= HSART_ART_MAX_DIM && (capacity) <= HSART_ART_MAX_CAPACITY && \
      (size_t)(capacity) <= SIZE_MAX / 2u / sizeof(uint16_t) / (size_t)(dim))               \
         ? 2u * (size_t)(dim) * (size_t)(capacity)                                           \
         : (size_t)0)
/**
 * Elements (uint16_t) of the weight buffer of a memory with 8-bit weights:
 * dim * capacity (2 * dim bytes a cell); 0 when out of range, as above.
 */
#define HSART_ART_WEIGHTS8_LENGTH(dim, capacity) (HSART_ART_WEIGHTS_LENGTH(dim, capacity) / 2u)
/** Elements (hsart_cell_t) of the cell buffer: capacity. */
#define HSART_ART_CELLS_LENGTH(capacity) ((size_t)(capacity))

/** Memory configuration; start from hsart_art_config_default(). */
typedef struct hsart_art_config {
    uint32_t dim;           /**< descriptor length M, 1..HSART_ART_MAX_DIM; default 128 */
    uint32_t capacity;      /**< most cells, 0..HSART_ART_MAX_CAPACITY; default 1024 */
    uint16_t vigilance;     /**< rho_q, unorm16, any value; default 64224 (0.98) */
    uint16_t choice;        /**< alpha_q, unorm16, >= 1; default 66 (0.001) */
    uint16_t learning_rate; /**< beta_q, unorm16, >= 1; default 65535 (1.0, fast learning) */
    uint16_t weight_bits;   /**< 16: unorm16 weights and descriptors (default; 0 means 16 too),
                                 8: unorm8 (docs/contract.md section 4.6); nothing else, and only the
                                 one format a build with HSART_WEIGHT_BITS keeps (options.h) */
} hsart_art_config_t;

/** Per-cell metadata, kept beside the weights. 16 bytes. */
typedef struct hsart_cell {
    uint32_t weight_sum;  /**< |w_j| in unorm16 units (257 times the bytes' sum with 8-bit weights),
                               kept current by learning (saves a sum per cell and frame) */
    uint32_t activations; /**< presentations the cell won with learning, its commit included */
    uint32_t first_frame; /**< frame index of its commit */
    uint32_t last_frame;  /**< frame index of its latest win with learning */
} hsart_cell_t;

/**
 * A memory instance. Fields are public for reading (diagnostics, the
 * Python shim); change them only through the functions below.
 */
typedef struct hsart_art {
    hsart_art_config_t config; /**< as validated by hsart_art_init; weight_bits 8 or 16 */
    uint16_t *weights;         /**< caller buffer, HSART_ART_WEIGHTS_LENGTH (or, 8-bit, HSART_ART_WEIGHTS8_LENGTH)
                                    (dim, capacity - map_cells) elements: the cells from map_cells on
                                    (read as bytes with 8-bit weights) */
    hsart_cell_t *cells;       /**< caller buffer, capacity elements */
    uint32_t count;            /**< committed cells, map_cells..capacity */
    uint32_t frames;           /**< presentations with learning so far: the next frame's index */
    uint32_t initialized;      /**< HSART_ART_INITIALIZED once hsart_art_init succeeded */
    const void *map;           /**< weights of cells 0..map_cells - 1 (uint16_t, or uint8_t with 8-bit weights),
                                    read-only (map.h); NULL without a map */
    const uint8_t *map_blob;   /**< the memory blob the map was taken from (map.h); NULL without a map */
    uint32_t map_cells;        /**< cells of the map, which never learn; 0 without a map */
    /** hsart_art_reset's part for a map, set by hsart_art_init_map (NULL without a map): through a
     *  pointer, so that a firmware without a map links none of the map's code. */
    hsart_status_t (*restore_map)(struct hsart_art *art);
} hsart_art_t;

/** hsart_art_t.initialized after a successful init. */
#define HSART_ART_INITIALIZED 0x48534152u /* "HSAR" */

/** The result of one presentation. */
typedef struct hsart_art_result {
    int32_t cell;            /**< winning (or new) cell, or HSART_ART_NO_CELL */
    bool is_new;             /**< the cell was committed by this presentation */
    uint32_t match;          /**< S_J = |min(I, w_J)| before learning; |I| for a new cell, 0 for none */
    uint32_t input_norm;     /**< |I| = dim * 65535, so match / input_norm is in [0, 1] */
    uint16_t match_q;        /**< floor(match * 65535 / input_norm), unorm16, for ranking */
    uint32_t frame;          /**< this presentation's frame index */
    uint32_t previous_frame; /**< the cell's last_frame before this presentation (= frame when new) */
    uint32_t first_frame;    /**< the cell's first_frame (= frame when new) */
} hsart_art_result_t;

/** @brief dim 128, capacity 1024, vigilance 0.98, choice 0.001, learning rate 1, 16-bit weights.
 *  @return the defaults */
HSART_API hsart_art_config_t hsart_art_config_default(void);

/**
 * @brief Buffer lengths for a configuration, checked for overflow.
 * @param config      dim and capacity
 * @param weights_len out: uint16_t elements, 2 * dim * capacity (dim * capacity with 8-bit weights)
 * @param cells_len   out: hsart_cell_t elements, capacity
 * @return HSART_OK, HSART_ERR_NULL_POINTER, HSART_ERR_DIMENSION,
 *         HSART_ERR_CAPACITY, HSART_ERR_WEIGHT_BITS (weight_bits not 0, 8
 *         or 16, or the format a build with HSART_WEIGHT_BITS left out), or
 *         HSART_ERR_SIZE_OVERFLOW when the weights' byte count does not fit
 *         in size_t.
 */
HSART_API hsart_status_t hsart_art_buffer_lengths(const hsart_art_config_t *config, size_t *weights_len,
                                        size_t *cells_len);

/**
 * @brief Bind caller buffers and validate the configuration once.
 *
 * The memory starts empty. Buffers need the natural alignment of their
 * element types; they may be NULL only when capacity is 0.
 *
 * @param art         the instance
 * @param config      the parameters, copied
 * @param weights     weights_len elements, caller memory
 * @param weights_len at least 2 * dim * capacity, dim * capacity with 8-bit
 *                    weights (hsart_art_buffer_lengths)
 * @param cells       cells_len elements, caller memory
 * @param cells_len   at least capacity
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_DIMENSION;
 *         HSART_ERR_CAPACITY; HSART_ERR_WEIGHT_BITS; HSART_ERR_CHOICE (alpha_q == 0);
 *         HSART_ERR_LEARNING_RATE (beta_q == 0); HSART_ERR_SIZE_OVERFLOW;
 *         HSART_ERR_BUFFER_TOO_SMALL. On error *art is marked uninitialized.
 */
HSART_API hsart_status_t hsart_art_init(hsart_art_t *art, const hsart_art_config_t *config, uint16_t *weights,
                              size_t weights_len, hsart_cell_t *cells, size_t cells_len);

/**
 * @brief Forget every cell and the frame count; the buffers stay bound.
 *        A memory with a map goes back to the map as it was attached
 *        (hsart_art_init_map): its cells, metadata and frame count.
 * @param art an initialized memory
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED
 */
HSART_API hsart_status_t hsart_art_reset(hsart_art_t *art);

/**
 * @brief Present one descriptor (docs/contract.md section 4).
 *
 * One pass over the committed cells, no sorting (in index order when the
 * frame count is even, in reverse when it is odd, which keeps the cache
 * warm across a learning stream and changes no result):
 * S_j = |min(I, w_j)|; j passes vigilance iff S_j * 65535 >= rho_q * |I|
 * (computed as S_j >= rho_q * dim, the same test); the winner J is the
 * passing cell with the largest T_j = S_j / (alpha_q + |w_j|), compared
 * exactly as S_a * (alpha_q + |w_b|) > S_b * (alpha_q + |w_a|) in 64 bits,
 * ties to the lowest index.
 *
 * With learn: the winner learns (unless it is a cell of a map, see above),
 * w_J <- floor((beta_q * min(I, w_J) + (65535 - beta_q) * w_J + 32767) / 65535)
 * (32-bit: at most 65535^2 + 32767 < 2^32), and its metadata and the frame
 * count advance; with no winner a new cell w = I is committed at index
 * count. Without learn nothing at all changes (recognise-only).
 *
 * Scaling and overflow: S_j and |w_j| are uint32 sums (see
 * HSART_ART_MAX_DIM); the choice products are uint64.
 *
 * @param art        an initialized memory with 16-bit weights
 * @param descriptor length elements, unorm16
 * @param length     must equal config.dim
 * @param learn      true to learn (and count the frame), false to recognise only
 * @param result     out, always written when the status is HSART_OK
 * @return HSART_OK; HSART_ERR_NULL_POINTER; HSART_ERR_NOT_INITIALIZED;
 *         HSART_ERR_WEIGHT_BITS for a memory with 8-bit weights
 *         (hsart_art_present8); HSART_ERR_DESCRIPTOR_LENGTH; HSART_ERR_MEMORY_FULL when a new cell
 *         is needed and count == capacity (nothing changes);
 *         HSART_ERR_SIZE_OVERFLOW when the frame count would pass 2^32 - 1.
 */
HSART_API hsart_status_t hsart_art_present(hsart_art_t *art, const uint16_t *descriptor, size_t length, bool learn,
                                 hsart_art_result_t *result);

/**
 * @brief hsart_art_present, also writing the match of every cell.
 *
 * In the same single pass: scores[j] = floor(S_j / dim), which is
 * floor(S_j * 65535 / |I|) (unorm16), for every cell j committed before
 * this presentation, and 65535 for the cell it commits. The sequence
 * matcher (seq.h) reads them. Elements from the memory's count on are not
 * written.
 *
 * Cost: one pass over the count committed cells, about c_cell * count + c_0
 * instructions, c_cell proportional to dim (a minimum and an addition per
 * weight, 2 * dim a cell; two weights a step on cores with the 32-bit SIMD
 * instructions). At dim 128, built with -Os: c_cell = 2,506 (Cortex-M0+),
 * 2,354 (Cortex-M3), 1,211 (Cortex-M4F), c_0 below 1,000: 0.64 M, 0.60 M and
 * 0.31 M instructions over 256 cells. Learning adds the update
 * of one cell's 2 * dim weights. Counted under QEMU (examples/firmware/bench.py,
 * docs/performance.md); hsart_art_present costs about the same.
 * @param art        an initialized memory
 * @param descriptor length elements, unorm16
 * @param length     must equal config.dim
 * @param learn      as hsart_art_present
 * @param result     out, as hsart_art_present
 * @param scores     out, scores_len elements
 * @param scores_len at least config.capacity
 * @return as hsart_art_present; HSART_ERR_NULL_POINTER for scores;
 *         HSART_ERR_BUFFER_TOO_SMALL when scores_len < capacity.
 */
HSART_API hsart_status_t hsart_art_present_scores(hsart_art_t *art, const uint16_t *descriptor, size_t length, bool learn,
                                        hsart_art_result_t *result, uint16_t *scores, size_t scores_len);

/**
 * @brief hsart_art_present for a memory with 8-bit weights.
 *
 * The same rules over S_j = 257 * S8_j (docs/contract.md section 4.6);
 * learning updates the 8-bit weights with the same formula. Cost: as
 * hsart_art_present_scores with half the bytes read a cell: at dim 128,
 * -Os, c_cell about 2,380 (Cortex-M0+), 2,225 (Cortex-M3) and 550
 * (Cortex-M4F, four bytes a step with USADA8): 0.61 M, 0.57 M and 0.14 M
 * instructions over 256 cells (docs/performance.md).
 * @param art        an initialized memory with weight_bits 8
 * @param descriptor length elements, unorm8 (hsart_art_narrow)
 * @param length     must equal config.dim
 * @param learn      as hsart_art_present
 * @param result     out, as hsart_art_present
 * @return as hsart_art_present; HSART_ERR_WEIGHT_BITS for a memory with
 *         16-bit weights.
 */
HSART_API hsart_status_t hsart_art_present8(hsart_art_t *art, const uint8_t *descriptor, size_t length, bool learn,
                                  hsart_art_result_t *result);

/**
 * @brief hsart_art_present_scores for a memory with 8-bit weights:
 *        scores[j] = floor(S_j / dim) with S_j = 257 * S8_j, unorm16.
 * @param art        an initialized memory with weight_bits 8
 * @param descriptor length elements, unorm8
 * @param length     must equal config.dim
 * @param learn      as hsart_art_present
 * @param result     out, as hsart_art_present
 * @param scores     out, scores_len elements
 * @param scores_len at least config.capacity
 * @return as hsart_art_present_scores; HSART_ERR_WEIGHT_BITS for a memory
 *         with 16-bit weights.
 */
HSART_API hsart_status_t hsart_art_present_scores8(hsart_art_t *art, const uint8_t *descriptor, size_t length,
                                         bool learn, hsart_art_result_t *result, uint16_t *scores,
                                         size_t scores_len);

/**
 * @brief Round a unorm16 descriptor to unorm8: out[i] = round(a_i * 255 / 65535)
 *        = floor((a_i + 128) / 257), in [0, 255].
 * @param descriptor length elements, unorm16
 * @param length     elements (any; 0 writes nothing)
 * @param out        length bytes; may be the descriptor's own buffer (it is
 *                   narrowed in place into its first length bytes)
 * @return HSART_OK; HSART_ERR_NULL_POINTER
 */
HSART_API hsart_status_t hsart_art_narrow(const uint16_t *descriptor, size_t length, uint8_t *out);

/**
 * @brief Weights of cell j: w then its complement part, 2 * dim unorm16.
 * @param art an initialized memory with 16-bit weights
 * @param j   a cell index
 * @return the cell's weights, or NULL when j >= count or the weights are 8-bit
 */
HSART_API const uint16_t *hsart_art_cell_weights(const hsart_art_t *art, uint32_t j);

/**
 * @brief Weights of cell j of a memory with 8-bit weights: 2 * dim unorm8.
 * @param art an initialized memory with weight_bits 8
 * @param j   a cell index
 * @return the cell's weights, or NULL when j >= count or the weights are 16-bit
 */
HSART_API const uint8_t *hsart_art_cell_weights8(const hsart_art_t *art, uint32_t j);

/**
 * @brief How well two cells' weights match: floor(|w_a AND w_b| / dim), the
 *        element-wise minimum of their 2 * dim weights summed (8-bit weights
 *        counted as 257 times their value), unorm16. A cell matches itself
 *        with |w_a| / dim: 65535 for a cell that learned one descriptor only,
 *        less for one that generalized. Cost: 2 * dim minima and adds.
 * @param art an initialized memory
 * @param a   a cell index
 * @param b   a cell index
 * @return the match, 0 .. 65535; 0 when either index is not below the count
 *         (or art is NULL or not initialized)
 */
HSART_API uint32_t hsart_art_cells_match(const hsart_art_t *art, uint32_t a, uint32_t b);

#ifdef __cplusplus
}
#endif

#endif /* HSART_ART_H */
