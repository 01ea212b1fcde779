/* sheet.h: the contact sheet of a run's frames (DIR/frames/contact_sheet.png): a few key
 * frames read back from their PNGs, a third of their size, three a row, each with a label strip
 * under it: its frame number, the test's input and the simulated time. */
#ifndef CTBARIG_RENDER_SHEET_H
#define CTBARIG_RENDER_SHEET_H

#include <stddef.h>

#define SHEET_FRAMES 6 /* key frames on a sheet (fewer if the run has fewer) */
#define SHEET_COLUMNS 3
#define SHEET_SHRINK 3 /* a tile is the frame's size / this */
#define SHEET_GAP 4    /* px between tiles and around them */

/* Picks up to `want` of the n frames (0-based, ascending): the first, the last, the frames of
 * the main channel's largest and smallest value (value[i], NaN where the frame has none), then
 * the middle of the widest gap between the picked ones until there are `want`. The count. */
int sheet_pick(const double *value, int n, int want, int *pick);

/* The sheet's size in px for k tiles of frames width x height (each with its label strip). */
void sheet_size(int k, int width, int height, int *sheet_width, int *sheet_height);

/* The top-left corner (px from the sheet's top-left) of tile i of frames width x height; its
 * label strip is the sheet_strip_height(tile height) px right under it, as wide as the tile. */
void sheet_tile_origin(int i, int width, int height, int *x0, int *y0);
int sheet_strip_height(int tile_height);
int sheet_text_size(int tile_height); /* px */

/* Writes dir/contact_sheet.png from the frames pick[0..k) (0-based: dir/frame_NNNNNN.png
 * numbered from 1), tile i labelled labels[i] (UTF-8) in the strip under it, on the
 * background bg (0..1 RGB), at zlib level `level`. 0, or -1 with err. */
int sheet_write(const char *dir, const int *pick, int k, const char *const *labels, const double bg[3], int level,
                char *err, size_t errlen);

#endif
