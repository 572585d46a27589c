/* A C program on radar-ppi's C API: reads a file of spokes, pushes them into a display
 * (north-up, day palette, CPU reference), and writes the picture as raw RGBA.
 *
 *   render_spokes SPOKES.bin SIZE OUT.rgba
 *
 * SPOKES.bin (little-endian): "RPPSPOKE", u32 count, then per spoke f64 time, f32 azimuth,
 * f32 heading (NaN = none), f32 range, u32 n, u8 samples[n]. capi/tests/c_api.rs writes it
 * from the HALO capture, builds this program with the system C compiler, runs it, and
 * compares its picture with the one the Rust engine draws. */
#include "radar_ppi.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what) {
    char message[512];
    rpp_last_error(message, sizeof message);
    fprintf(stderr, "render_spokes: %s: %s\n", what, message);
    return 1;
}

static int read_exact(FILE *f, void *dst, size_t n) { return fread(dst, 1, n, f) == n; }

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: render_spokes SPOKES.bin SIZE OUT.rgba\n");
        return 2;
    }
    FILE *in = fopen(argv[1], "rb");
    if (!in) {
        perror(argv[1]);
        return 1;
    }
    char magic[8];
    uint32_t count = 0;
    if (!read_exact(in, magic, 8) || memcmp(magic, "RPPSPOKE", 8) != 0 || !read_exact(in, &count, 4)) {
        fprintf(stderr, "render_spokes: %s: not a spoke file\n", argv[1]);
        return 1;
    }
    RppConfig config = {0};
    config.size = (uint32_t)atoi(argv[2]);
    config.range_m = 0.0f; /* the radar's own */
    config.orientation = RPP_NORTH_UP;
    config.palette = RPP_PALETTE_DAY;
    config.use_gpu = 0;
    RppDisplay *display = NULL;
    if (rpp_display_new(&config, &display) != RPP_OK) return fail("rpp_display_new");

    uint8_t samples[65536];
    for (uint32_t k = 0; k < count; k++) {
        double time_s;
        float azimuth, heading, range;
        uint32_t n;
        if (!read_exact(in, &time_s, 8) || !read_exact(in, &azimuth, 4) || !read_exact(in, &heading, 4) ||
            !read_exact(in, &range, 4) || !read_exact(in, &n, 4) || n > sizeof samples || !read_exact(in, samples, n)) {
            fprintf(stderr, "render_spokes: spoke %u is cut short\n", k);
            return 1;
        }
        if (rpp_push_spoke(display, time_s, azimuth, heading, range, samples, n) != RPP_OK) return fail("rpp_push_spoke");
    }
    fclose(in);

    /* A null display is an error with a reason, not a crash. */
    if (rpp_push_heading(NULL, 0.0, 0.0) != RPP_ERROR_ARGUMENT) return fail("rpp_push_heading(NULL)");

    RppCounters counters;
    if (rpp_counters(display, &counters) != RPP_OK) return fail("rpp_counters");
    size_t len = (size_t)config.size * config.size * 4;
    uint8_t *rgba = malloc(len);
    if (!rgba || rpp_read_rgba(display, rgba, len) != RPP_OK) return fail("rpp_read_rgba");
    FILE *out = fopen(argv[3], "wb");
    if (!out || fwrite(rgba, 1, len, out) != len || fclose(out) != 0) {
        perror(argv[3]);
        return 1;
    }
    printf("radar-ppi %s: %llu spokes, %llu drawn, %llu skipped, %llu rotations\n", rpp_version(),
           (unsigned long long)counters.received, (unsigned long long)counters.drawn,
           (unsigned long long)counters.skipped, (unsigned long long)counters.rotations);
    free(rgba);
    rpp_display_free(display);
    return 0;
}
