/**
 * Natural logarithm, exponential and atan2 from + − × ÷ only, so every JS engine computes the same
 * bits (Math.log and Math.exp are only approximately specified and do differ between engines).
 * Both reduce the argument exactly (halving, doubling and adding ln 2 a whole number of times)
 * and then sum a fixed number of series terms in a fixed order: the result is a deterministic
 * function of the input, accurate to a few units in the last place. atan2 likewise, from
 * + − × ÷ and sqrt (exact in IEEE 754).
 */

/** 2·atanh(z) = ln((1 + z) / (1 − z)) for |z| ≤ 1/3: 2·Σ z^(2k+1)/(2k+1), 30 terms (z^61 < 1e-29). */
function twoAtanh(z: number): number {
  const z2 = z * z;
  let term = z,
    sum = 0;
  for (let k = 0; k < 30; k++) {
    sum += term / (2 * k + 1);
    term *= z2;
  }
  return 2 * sum;
}

/**
 * ln 2 split as in fdlibm (Cody–Waite): LN2_HI has only 32 significant bits, so k·LN2_HI is
 * exact for |k| < 2^20 and the reduction x − k·ln 2 loses nothing.
 */
const LN2_HI = 6.9314718036912381649e-1;
const LN2_LO = 1.90821492927058770002e-10;
export const LN2 = LN2_HI + LN2_LO;

/** Natural logarithm of a finite x > 0 (RangeError otherwise). */
export function ln(x: number): number {
  if (!(x > 0) || !Number.isFinite(x)) throw new RangeError(`ln: expected a finite number > 0, got ${x}`);
  // x = m · 2^k with m in [1/√2, √2): scaling by 2 is exact.
  let k = 0;
  while (x >= 1.4142135623730951) {
    x /= 2;
    k++;
  }
  while (x < 0.7071067811865476) {
    x *= 2;
    k--;
  }
  return k * LN2_HI + twoAtanh((x - 1) / (x + 1)) + k * LN2_LO;
}

/** e^x for finite x with |x| ≤ 700 (RangeError otherwise: the result would over- or underflow). */
export function exp(x: number): number {
  if (!(Math.abs(x) <= 700)) throw new RangeError(`exp: expected a number in [-700, 700], got ${x}`);
  // x = k·ln 2 + r with |r| ≤ ln 2 / 2 (+ rounding), then e^r by its Taylor series (25 terms: 0.35^25/25! < 1e-36).
  let k = 0;
  while (x - k * LN2 > LN2 / 2) k++;
  while (x - k * LN2 < -LN2 / 2) k--;
  x = x - k * LN2_HI - k * LN2_LO;
  let term = 1,
    sum = 1;
  for (let i = 1; i <= 25; i++) {
    term *= x / i;
    sum += term;
  }
  while (k > 0) {
    sum *= 2;
    k--;
  }
  while (k < 0) {
    sum /= 2;
    k++;
  }
  return sum;
}

const HALF_PI = 1.5707963267948966;
const PI = 3.141592653589793;

/**
 * atan(t) for t in [0, 1]: two half-angle reductions, atan(t) = 2 atan(t / (1 + sqrt(1 + t²))),
 * bring t below tan(pi/16) ~ 0.2, where the odd Taylor series to t^15 is accurate to ~1e-12.
 */
function atan01(t: number): number {
  const a = t / (1 + Math.sqrt(1 + t * t));
  const b = a / (1 + Math.sqrt(1 + a * a));
  const b2 = b * b;
  const s =
    b * (1 + b2 * (-1 / 3 + b2 * (1 / 5 + b2 * (-1 / 7 + b2 * (1 / 9 + b2 * (-1 / 11 + b2 * (1 / 13 - b2 / 15)))))));
  return 4 * s;
}

/** The angle of the vector (x, y) from the +x axis, in (-pi, pi]; 0 for the zero vector. */
export function atan2(y: number, x: number): number {
  const ax = Math.abs(x),
    ay = Math.abs(y);
  if (ax === 0 && ay === 0) return 0;
  let a = ay <= ax ? atan01(ay / ax) : HALF_PI - atan01(ax / ay);
  if (x < 0) a = PI - a;
  return y < 0 ? -a : a;
}

/**
 * sin and cos of a small angle (|x| <= pi/4), by their Taylor series to x^17 (error < 1e-16 in
 * that range): plain arithmetic, so every JS engine gives the same bits. For the ground's slope.
 */
export function sinCosSmall(x: number): { sin: number; cos: number } {
  if (!(Math.abs(x) <= PI / 4 + 1e-12)) throw new RangeError(`sinCosSmall: |x| must be at most pi/4, got ${x}`);
  const x2 = x * x;
  let s = 0,
    c = 0,
    ts = x,
    tc = 1;
  for (let k = 1; k <= 9; k++) {
    s += ts;
    c += tc;
    ts *= -x2 / (2 * k * (2 * k + 1));
    tc *= -x2 / ((2 * k - 1) * (2 * k));
  }
  return { sin: s, cos: c };
}
