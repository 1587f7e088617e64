/* quantize.c - ctrl_quantize_i16 and ctrl_quantize_i8 (rlarm_ctrl.h), apart from
 * ctrl.c because they compute in double: the host and the exporter use them; the
 * MCU's control step links without them (and so without any software double
 * arithmetic). */
#include "rlarm_ctrl.h"

/* The scale of n weights for integers of magnitude up to m (rlarm_ctrl.h); the
 * double arithmetic is the exporter's, operation for operation. */
static double quant_scale(const float *w, uint32_t stride, uint32_t n, double m)
{
    double big = 0.0;
    for (uint32_t i = 0; i < n; i++) {
        const double a = (double)w[i * stride];
        const double mag = a < 0.0 ? -a : a;
        big = mag > big ? mag : big;
    }
    return big > 0.0 ? big / m : 1.0;
}

/* The integer of weight a at scale, saturated to +/- m. floor of the non-negative
 * |a| / scale + 0.5 (< 2^31 here) is its truncation. */
static int32_t quant_one(float a, double scale, int32_t m)
{
    const double d = (double)a;
    const double r = (d < 0.0 ? -d : d) / scale + 0.5;
    const int32_t v = r >= (double)m ? m : (int32_t)r;
    return d < 0.0 ? -v : v;
}

float ctrl_quantize_i16(const float *w, uint32_t stride, uint32_t n, int16_t *q)
{
    const double scale = quant_scale(w, stride, n, 32767.0);
    for (uint32_t i = 0; i < n; i++)
        q[i] = (int16_t)quant_one(w[i * stride], scale, 32767);
    return (float)scale;
}

float ctrl_quantize_i8(const float *w, uint32_t stride, uint32_t n, int8_t *q)
{
    const double scale = quant_scale(w, stride, n, 127.0);
    for (uint32_t i = 0; i < n; i++)
        q[i] = (int8_t)quant_one(w[i * stride], scale, 127);
    return (float)scale;
}
