// Welch power spectral density: Hann window, 50 % overlap, mean removed per segment,
// one-sided, in units of signal^2 / Hz.

// In-place radix-2 FFT of (re, im), length a power of two.
export function fft(re, im) {
  const n = re.length;
  for (let i = 1, j = 0; i < n; i++) {
    let bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      [re[i], re[j]] = [re[j], re[i]];
      [im[i], im[j]] = [im[j], im[i]];
    }
  }
  for (let len = 2; len <= n; len <<= 1) {
    const ang = (-2 * Math.PI) / len;
    const wr = Math.cos(ang);
    const wi = Math.sin(ang);
    for (let i = 0; i < n; i += len) {
      let cr = 1;
      let ci = 0;
      for (let k = 0; k < len / 2; k++) {
        const a = i + k;
        const b = a + len / 2;
        const xr = re[b] * cr - im[b] * ci;
        const xi = re[b] * ci + im[b] * cr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
        const nr = cr * wr - ci * wi;
        ci = cr * wi + ci * wr;
        cr = nr;
      }
    }
  }
}

// Sample rate from the median time step (the writer's decimation keeps steps uniform
// except possibly the last one).
export function sampleRate(t) {
  const d = [];
  for (let i = 1; i < t.length; i++) d.push(t[i] - t[i - 1]);
  if (!d.length) return 0;
  d.sort((a, b) => a - b);
  const med = d[d.length >> 1];
  return med > 0 ? 1 / med : 0;
}

// Segment length: half the record (three 50 %-overlapping segments), even, at least 8.
export function segmentLength(n) {
  return Math.max(8, 2 * Math.floor(n / 4));
}

// Returns {f, p, seg, segments}; segments are zero-padded to a power of two for the FFT and
// non-finite samples count as the segment mean.
export function welch(x, fs, seg = segmentLength(x.length)) {
  const n = x.length;
  if (n < 8 || !(fs > 0) || seg > n) return { f: [], p: [], seg: 0, segments: 0 };
  let nfft = 1;
  while (nfft < seg) nfft *= 2;
  const w = new Float64Array(seg);
  let wss = 0;
  for (let i = 0; i < seg; i++) {
    w[i] = 0.5 - 0.5 * Math.cos((2 * Math.PI * i) / seg);
    wss += w[i] * w[i];
  }
  const half = nfft / 2;
  const hop = seg / 2;
  const acc = new Float64Array(half + 1);
  const re = new Float64Array(nfft);
  const im = new Float64Array(nfft);
  let segments = 0;
  for (let start = 0; start + seg <= n; start += hop) {
    let mean = 0;
    let cnt = 0;
    for (let i = 0; i < seg; i++) {
      const v = x[start + i];
      if (Number.isFinite(v)) {
        mean += v;
        cnt++;
      }
    }
    mean = cnt ? mean / cnt : 0;
    re.fill(0);
    im.fill(0);
    for (let i = 0; i < seg; i++) {
      const v = x[start + i];
      re[i] = (Number.isFinite(v) ? v - mean : 0) * w[i];
    }
    fft(re, im);
    for (let k = 0; k <= half; k++) acc[k] += re[k] * re[k] + im[k] * im[k];
    segments++;
  }
  const f = [];
  const p = [];
  const scale = 1 / (fs * wss * segments);
  for (let k = 0; k <= half; k++) {
    const onesided = k === 0 || k === half ? 1 : 2;
    f.push((k * fs) / nfft);
    p.push(acc[k] * scale * onesided);
  }
  return { f, p, seg, segments };
}
