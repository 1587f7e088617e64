/* quantize.c - ctrl_quantize_i16 (rlarm_ctrl.h), apart from ctrl.c because it
 * computes in double: the host and the exporter use it; the MCU's control step
 * links without it (and so without any software double arithmetic). */
#include "rlarm_ctrl.h"

/* See rlarm_ctrl.h; the double arithmetic is the exporter's, operation for
 * operation. floor of the non-negative a + 0.5 (< 2^31 here) is its truncation. */
float ctrl_quantize_i16(const float *w, uint32_t stride, uint32_t n, int16_t *q)
{
    double m = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const double a = (double)w[i * stride];
        const double mag = a < 0.0 ? -a : a;
        m = mag > m ? mag : m;
    }
    const double scale = m > 0.0 ? m / 32767.0 : 1.0;
    for (uint32_t i = 0; i < n; i++) {
        const double a = (double)w[i * stride];
        const double r = (a < 0.0 ? -a : a) / scale + 0.5;
        const int32_t v = r >= 32767.0 ? 32767 : (int32_t)r;
        q[i] = (int16_t)(a < 0.0 ? -v : v);
    }
    return (float)scale;
}
