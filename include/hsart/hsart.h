/**
 * @file hsart.h
 * @brief hsart: visual loop-closure detection for microcontrollers.
 *
 * Include this one header for the whole public API:
 * - status.h: status codes and hsart_status_str();
 * - hs.h: the vision module (HS binning and the descriptor);
 * - art.h: the visual memory (Fuzzy ART view cells);
 * - map.h: a taught map in flash, used in place under a memory that learns;
 * - loop.h: single-frame loop candidates and a consistency-chain filter;
 * - seq.h: sequence matching over the view cells (the temporal filter);
 * - tracker.h: the whole per-frame pipeline, one call per camera frame;
 * - wm.h: a working memory bounded in RAM, its other cells in a store;
 * - snapshot.h: the whole tracker saved and resumed exactly (format version 3);
 * - persist.h: the versioned, CRC-checked storage format of a memory;
 * - stream.h: saving and loading either through callbacks, without a copy;
 * - journal.h: power-loss-safe A/B storage of a snapshot or a memory in
 *   flash, in one call or in bounded steps;
 * - version.h: library and ABI versions.
 * options.h lists the compile-time options.
 */
#ifndef HSART_HSART_H
#define HSART_HSART_H

#include "hsart/options.h"
#include "hsart/status.h"
#include "hsart/version.h"
#include "hsart/hs.h"
#include "hsart/art.h"
#include "hsart/map.h"
#include "hsart/loop.h"
#include "hsart/seq.h"
#include "hsart/tracker.h"
#include "hsart/snapshot.h"
#include "hsart/persist.h"
#include "hsart/stream.h"
#include "hsart/journal.h"
#include "hsart/wm.h"

#endif /* HSART_HSART_H */
