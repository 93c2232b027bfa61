/*
 * Figure-eight reference (reference §5): the Lissajous curve the paper tracks,
 *   p(t) = scale * (cos(2 pi t / T), sin(4 pi t / T) / 2, 0)
 *   v(t) = scale * (-(2 pi / T) sin(2 pi t / T), (2 pi / T) cos(4 pi t / T), 0)
 * relative to its centre. The policy tracks it by being fed the offset to p(t) and v(t).
 * It starts at (scale, 0, 0) from the centre, so fly to that point before switching it on
 * (or accept a start clipped to the figure-eight position clip).
 */
#ifndef ROTORLAB_FIGURE_EIGHT_H
#define ROTORLAB_FIGURE_EIGHT_H

#ifdef __cplusplus
extern "C" {
#endif

/* Shortest period accepted: the paper's fastest is 3.5 s; below 1 s the reference speed is
 * far outside what the velocity clip lets the policy see. */
#define ROTORLAB_FIGURE_EIGHT_MIN_PERIOD_S 1.0f

/* Position and velocity offsets at time t (s) since the mode was switched on. Returns 0, or
 * -1 (and zero offsets: hover at the centre) for a period below the minimum, a non-finite
 * period or scale. */
int rotorlab_figure_eight(float t_s, float period_s, float scale, float position[3], float velocity[3]);

#ifdef __cplusplus
}
#endif

#endif /* ROTORLAB_FIGURE_EIGHT_H */
