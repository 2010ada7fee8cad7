/* The floor for the 200x200 course cases: a process that only writes two
 * 200x200 24-bit TGAs (a colour image and a depth image) and exits.
 *
 * usage: write_two_tgas out.tga depth.tga [W H]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int write_tga(const char *path, int w, int h, unsigned char fill) {
    unsigned char header[18];
    size_t n = (size_t)w * (size_t)h * 3;
    unsigned char *pixels = malloc(n);
    FILE *f;
    int ok;
    if (!pixels) return 0;
    memset(pixels, fill, n);
    memset(header, 0, sizeof header);
    header[2] = 2; /* uncompressed true-colour */
    header[12] = (unsigned char)(w & 0xff);
    header[13] = (unsigned char)(w >> 8);
    header[14] = (unsigned char)(h & 0xff);
    header[15] = (unsigned char)(h >> 8);
    header[16] = 24;
    header[17] = 32; /* top-left origin */
    f = fopen(path, "wb");
    ok = f && fwrite(header, 1, sizeof header, f) == sizeof header &&
         fwrite(pixels, 1, n, f) == n;
    if (f && fclose(f) != 0) ok = 0;
    free(pixels);
    return ok;
}

int main(int argc, char **argv) {
    int w = 200, h = 200;
    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: write_two_tgas out.tga depth.tga [W H]\n");
        return 2;
    }
    if (argc == 5) {
        w = atoi(argv[3]);
        h = atoi(argv[4]);
        if (w <= 0 || h <= 0 || w > 65535 || h > 65535) {
            fprintf(stderr, "write_two_tgas: bad size\n");
            return 2;
        }
    }
    if (!write_tga(argv[1], w, h, 25) || !write_tga(argv[2], w, h, 0)) {
        fprintf(stderr, "write_two_tgas: cannot write output\n");
        return 1;
    }
    return 0;
}
