#include "beeview/geo/solar_position.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "beeview/core/angles.h"
#include "beeview/core/input_error.h"

namespace beeview::geo {
namespace {

// Periodic terms A cos(B + C tau), Reda & Andreas (2004) Table A4.2.
struct Term {
  double a, b, c;
};

constexpr Term kL0[] = {
    {175347046, 0, 0},           {3341656, 4.6692568, 6283.07585}, {34894, 4.6261, 12566.1517},
    {3497, 2.7441, 5753.3849},   {3418, 2.8289, 3.5231},           {3136, 3.6277, 77713.7715},
    {2676, 4.4181, 7860.4194},   {2343, 6.1352, 3930.2097},        {1324, 0.7425, 11506.7698},
    {1273, 2.0371, 529.691},     {1199, 1.1096, 1577.3435},        {990, 5.233, 5884.927},
    {902, 2.045, 26.298},        {857, 3.508, 398.149},            {780, 1.179, 5223.694},
    {753, 2.533, 5507.553},      {505, 4.583, 18849.228},          {492, 4.205, 775.523},
    {357, 2.92, 0.067},          {317, 5.849, 11790.629},          {284, 1.899, 796.298},
    {271, 0.315, 10977.079},     {243, 0.345, 5486.778},           {206, 4.806, 2544.314},
    {205, 1.869, 5573.143},      {202, 2.458, 6069.777},          {156, 0.833, 213.299},
    {132, 3.411, 2942.463},      {126, 1.083, 20.775},             {115, 0.645, 0.98},
    {103, 0.636, 4694.003},      {102, 0.976, 15720.839},          {102, 4.267, 7.114},
    {99, 6.21, 2146.17},         {98, 0.68, 155.42},               {86, 5.98, 161000.69},
    {85, 1.3, 6275.96},          {85, 3.67, 71430.7},              {80, 1.81, 17260.15},
    {79, 3.04, 12036.46},        {75, 1.76, 5088.63},              {74, 3.5, 3154.69},
    {74, 4.68, 801.82},          {70, 0.83, 9437.76},              {62, 3.98, 8827.39},
    {61, 1.82, 7084.9},          {57, 2.78, 6286.6},               {56, 4.39, 14143.5},
    {56, 3.47, 6279.55},         {52, 0.19, 12139.55},             {52, 1.33, 1748.02},
    {51, 0.28, 5856.48},         {49, 0.49, 1194.45},              {41, 5.37, 8429.24},
    {41, 2.4, 19651.05},         {39, 6.17, 10447.39},             {37, 6.04, 10213.29},
    {37, 2.57, 1059.38},         {36, 1.71, 2352.87},              {36, 1.78, 6812.77},
    {33, 0.59, 17789.85},        {30, 0.44, 83996.85},             {30, 2.74, 1349.87},
    {25, 3.16, 4690.48}};
constexpr Term kL1[] = {
    {628331966747, 0, 0}, {206059, 2.678235, 6283.07585}, {4303, 2.6351, 12566.1517}, {425, 1.59, 3.523},
    {119, 5.796, 26.298}, {109, 2.966, 1577.344},         {93, 2.59, 18849.23},       {72, 1.14, 529.69},
    {68, 1.87, 398.15},   {67, 4.41, 5507.55},            {59, 2.89, 5223.69},        {56, 2.17, 155.42},
    {45, 0.4, 796.3},     {36, 0.47, 775.52},             {29, 2.65, 7.11},           {21, 5.34, 0.98},
    {19, 1.85, 5486.78},  {19, 4.97, 213.3},              {17, 2.99, 6275.96},        {16, 0.03, 2544.31},
    {16, 1.43, 2146.17},  {15, 1.21, 10977.08},           {12, 2.83, 1748.02},        {12, 3.26, 5088.63},
    {12, 5.27, 1194.45},  {12, 2.08, 4694},               {11, 0.77, 553.57},         {10, 1.3, 6286.6},  // 6286.6 as in Meeus (1998); some copies of the table print 3286.6 (< 1e-8 deg apart here)
   
    {10, 4.24, 1349.87},  {9, 2.7, 242.73},               {9, 5.64, 951.72},          {8, 5.3, 2352.87},
    {6, 2.65, 9437.76},   {6, 4.67, 4690.48}};
constexpr Term kL2[] = {{52919, 0, 0},      {8720, 1.0721, 6283.0758}, {309, 0.867, 12566.152}, {27, 0.05, 3.52},
                        {16, 5.19, 26.3},   {16, 3.68, 155.42},        {10, 0.76, 18849.23},    {9, 2.06, 77713.77},
                        {7, 0.83, 775.52},  {5, 4.66, 1577.34},        {4, 1.03, 7.11},         {4, 3.44, 5573.14},
                        {3, 5.14, 796.3},   {3, 6.05, 5507.55},        {3, 1.19, 242.73},       {3, 6.12, 529.69},
                        {3, 0.31, 398.15},  {3, 2.28, 553.57},         {2, 4.38, 5223.69},      {2, 3.75, 0.98}};
constexpr Term kL3[] = {{289, 5.844, 6283.076}, {35, 0, 0},          {17, 5.49, 12566.15}, {3, 5.2, 155.42},
                        {1, 4.72, 3.52},        {1, 5.3, 18849.23}, {1, 5.97, 242.73}};
constexpr Term kL4[] = {{114, 3.142, 0}, {8, 4.13, 6283.08}, {1, 3.84, 12566.15}};
constexpr Term kL5[] = {{1, 3.14, 0}};
constexpr Term kB0[] = {
    {280, 3.199, 84334.662}, {102, 5.422, 5507.553}, {80, 3.88, 5223.69}, {44, 3.7, 2352.87}, {32, 4, 1577.34}};
constexpr Term kB1[] = {{9, 3.9, 5507.55}, {6, 1.73, 5223.69}};
constexpr Term kR0[] = {
    {100013989, 0, 0},       {1670700, 3.0984635, 6283.07585}, {13956, 3.05525, 12566.1517},
    {3084, 5.1985, 77713.7715}, {1628, 1.1739, 5753.3849},     {1576, 2.8469, 7860.4194},
    {925, 5.453, 11506.77},  {542, 4.564, 3930.21},            {472, 3.661, 5884.927},
    {346, 0.964, 5507.553},  {329, 5.9, 5223.694},             {307, 0.299, 5573.143},
    {243, 4.273, 11790.629}, {212, 5.847, 1577.344},           {186, 5.022, 10977.079},
    {175, 3.012, 18849.228}, {110, 5.055, 5486.778},           {98, 0.89, 6069.78},
    {86, 5.69, 15720.84},    {86, 1.27, 161000.69},            {65, 0.27, 17260.15},
    {63, 0.92, 529.69},      {57, 2.01, 83996.85},             {56, 5.24, 71430.7},
    {49, 3.25, 2544.31},     {47, 2.58, 775.52},               {45, 5.54, 9437.76},
    {43, 6.01, 6275.96},     {39, 5.36, 4694},                 {38, 2.39, 8827.39},
    {37, 0.83, 19651.05},    {37, 4.9, 12139.55},              {36, 1.67, 12036.46},
    {35, 1.84, 2942.46},     {33, 0.24, 7084.9},               {32, 0.18, 5088.63},
    {32, 1.78, 398.15},      {28, 1.21, 6286.6},               {28, 1.9, 6279.55},
    {26, 4.59, 10447.39}};
constexpr Term kR1[] = {{103019, 1.10749, 6283.07585}, {1721, 1.0644, 12566.1517}, {702, 3.142, 0},
                        {32, 1.02, 18849.23},          {31, 2.84, 5507.55},        {25, 1.32, 5223.69},
                        {18, 1.42, 1577.34},           {10, 5.91, 10977.08},       {9, 1.42, 6275.96},
                        {9, 0.27, 5486.78}};
constexpr Term kR2[] = {{4359, 5.7846, 6283.0758}, {124, 5.579, 12566.152}, {12, 3.14, 0},
                        {9, 3.63, 77713.77},       {6, 1.87, 5573.14},      {3, 5.47, 18849.23}};
constexpr Term kR3[] = {{145, 4.273, 6283.076}, {7, 3.92, 12566.15}};
constexpr Term kR4[] = {{4, 2.56, 6283.08}};

// Nutation, Table A4.3: the multiples Y0..Y4 of X0..X4, and the
// coefficients a, b (longitude) and c, d (obliquity), in 0.0001".
struct NutationTerm {
  int y[5];
  double a, b, c, d;
};
constexpr NutationTerm kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9}, {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1},
    {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},      {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5},
    {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},        {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0},
    {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},       {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0},
    {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},          {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3},
    {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},              {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0},
    {{0, 0, -1, 2, 2}, 123, 0, -53, 0},             {{2, 0, 0, 0, 0}, 63, 0, 0, 0},
    {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},             {{2, 0, -1, 2, 2}, -59, 0, 26, 0},
    {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},           {{0, 0, 1, 2, 1}, -51, 0, 27, 0},
    {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},                {{0, 0, -2, 2, 1}, 46, 0, -24, 0},
    {{2, 0, 0, 2, 2}, -38, 0, 16, 0},               {{0, 0, 2, 2, 2}, -31, 0, 13, 0},
    {{0, 0, 2, 0, 0}, 29, 0, 0, 0},                 {{-2, 0, 1, 2, 2}, 29, 0, -12, 0},
    {{0, 0, 0, 2, 0}, 26, 0, 0, 0},                 {{-2, 0, 0, 2, 0}, -22, 0, 0, 0},
    {{0, 0, -1, 2, 1}, 21, 0, -10, 0},              {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0},
    {{2, 0, -1, 0, 1}, 16, 0, -8, 0},               {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0},
    {{0, 1, 0, 0, 1}, -15, 0, 9, 0},                {{-2, 0, 1, 0, 1}, -13, 0, 7, 0},
    {{0, -1, 0, 0, 1}, -12, 0, 6, 0},               {{0, 0, 2, -2, 0}, 11, 0, 0, 0},
    {{2, 0, -1, 2, 1}, -10, 0, 5, 0},               {{2, 0, 1, 2, 2}, -8, 0, 3, 0},
    {{0, 1, 0, 2, 2}, 7, 0, -3, 0},                 {{-2, 1, 1, 0, 0}, -7, 0, 0, 0},
    {{0, -1, 0, 2, 2}, -7, 0, 3, 0},                {{2, 0, 0, 2, 1}, -7, 0, 3, 0},
    {{2, 0, 1, 0, 0}, 6, 0, 0, 0},                  {{-2, 0, 2, 2, 2}, 6, 0, -3, 0},
    {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},                {{2, 0, -2, 0, 1}, -6, 0, 3, 0},
    {{2, 0, 0, 0, 1}, -6, 0, 3, 0},                 {{0, -1, 1, 0, 0}, 5, 0, 0, 0},
    {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},               {{-2, 0, 0, 0, 1}, -5, 0, 3, 0},
    {{0, 0, 2, 2, 1}, -5, 0, 3, 0},                 {{-2, 0, 2, 0, 1}, 4, 0, 0, 0},
    {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},                 {{0, 0, 1, -2, 0}, 4, 0, 0, 0},
    {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},                {{-2, 1, 0, 0, 0}, -4, 0, 0, 0},
    {{1, 0, 0, 0, 0}, -4, 0, 0, 0},                 {{0, 0, 1, 2, 0}, 3, 0, 0, 0},
    {{0, 0, -2, 2, 2}, -3, 0, 0, 0},                {{-1, -1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, 1, 1, 0, 0}, -3, 0, 0, 0},                 {{0, -1, 1, 2, 2}, -3, 0, 0, 0},
    {{2, -1, -1, 2, 2}, -3, 0, 0, 0},               {{0, 0, 3, 2, 2}, -3, 0, 0, 0},
    {{2, -1, 0, 2, 2}, -3, 0, 0, 0}};

template <std::size_t N>
double series(const Term (&terms)[N], double tau) {
  double s = 0;
  for (const Term& t : terms) s += t.a * std::cos(t.b + t.c * tau);
  return s;
}

// Angle limited to [0, 360) (the paper's "limit to 0-360").
double limit360(double deg) {
  double r = std::fmod(deg, 360.0);
  if (r < 0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

double rad(double deg) { return deg * kDegToRad; }
double deg(double r) { return r / kDegToRad; }

// Third-order polynomial a + b t + c t^2 + t^3 / d of the nutation arguments.
double poly3(double a, double b, double c, double inv_d, double t) { return a + t * (b + t * (c + t * inv_d)); }

void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw InputError("", 0, field, what);
}

// The Gregorian calendar from 1582-10-15 on, the Julian one before.
bool gregorian(int y, int m, int d) { return y > 1582 || (y == 1582 && (m > 10 || (m == 10 && d >= 15))); }

int days_in_month(int y, int m) {
  static const int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = y > 1582 ? ((y % 4 == 0 && y % 100 != 0) || y % 400 == 0) : y % 4 == 0;
  return m == 2 && leap ? 29 : kDays[m - 1];
}

}  // namespace

double julian_day(const UtcTime& t) {
  // SPA eq. 4: JD = INT(365.25 (Y + 4716)) + INT(30.6001 (M + 1)) + D + B - 1524.5,
  // with Y - 1, M + 12 for January and February, B = 2 - A + INT(A / 4),
  // A = INT(Y / 100) in the Gregorian calendar (JD >= 2299160), B = 0 before.
  int y = t.year, m = t.month;
  if (m < 3) --y, m += 12;
  const double d = t.day + (t.hour + (t.minute + t.second / 60.0) / 60.0) / 24.0;
  double jd = std::floor(365.25 * (y + 4716.0)) + std::floor(30.6001 * (m + 1)) + d - 1524.5;
  if (gregorian(t.year, t.month, t.day)) {
    const double a = std::trunc(y / 100.0);
    jd += 2 - a + std::trunc(a / 4.0);
  }
  return jd;
}

UtcTime parse_utc_time(const std::string& text, const std::string& label, int line, const std::string& field) {
  auto fail = [&](const std::string& why) -> UtcTime {
    throw InputError(label, line, field,
                     why + " in '" + text + "': expected ISO 8601 with a zone, e.g. 2026-06-21T10:30:00Z or 2026-06-21T12:30:00+02:00");
  };
  const char* s = text.c_str();
  auto digits = [&](int n, int& out) {
    out = 0;
    for (int i = 0; i < n; ++i, ++s) {
      if (*s < '0' || *s > '9') return false;
      out = out * 10 + (*s - '0');
    }
    return true;
  };
  auto expect = [&](char c) { return *s == c ? (++s, true) : false; };
  UtcTime t;
  bool negative_year = false;
  if (*s == '-') negative_year = true, ++s;
  if (!digits(4, t.year) || !expect('-') || !digits(2, t.month) || !expect('-') || !digits(2, t.day))
    return fail("no date YYYY-MM-DD");
  if (negative_year) t.year = -t.year;
  if (!(expect('T') || expect(' '))) return fail("no time after the date (T hh:mm:ss)");
  if (!digits(2, t.hour) || !expect(':') || !digits(2, t.minute)) return fail("no time hh:mm");
  int sec = 0;
  double frac = 0;
  if (expect(':')) {
    if (!digits(2, sec)) return fail("no seconds after hh:mm:");
    if (*s == '.' || *s == ',') {
      ++s;
      double scale = 0.1;
      if (*s < '0' || *s > '9') return fail("no digits after the decimal point");
      for (; *s >= '0' && *s <= '9'; ++s, scale *= 0.1) frac += (*s - '0') * scale;
    }
  }
  t.second = sec + frac;
  int offset_min = 0;
  if (expect('Z') || expect('z')) {
  } else if (*s == '+' || *s == '-') {
    const int sign = *s == '-' ? -1 : 1;
    ++s;
    int oh = 0, om = 0;
    if (!digits(2, oh)) return fail("a zone offset needs hh:mm");
    if (expect(':')) {
      if (!digits(2, om)) return fail("a zone offset needs hh:mm");
    } else if (!digits(2, om)) {
      return fail("a zone offset needs hh:mm");
    }
    if (om > 59 || oh * 60 + om > 18 * 60) return fail("zone offset out of range (at most 18:00)");
    offset_min = sign * (oh * 60 + om);
  } else {
    return fail(*s ? "unexpected text after the time" : "no time zone (Z or +hh:mm)");
  }
  if (*s) return fail("unexpected text after the time zone");
  if (t.month < 1 || t.month > 12) return fail("month out of range");
  if (t.day < 1 || t.day > days_in_month(t.year, t.month)) return fail("day out of range for the month");
  if (t.year == 1582 && t.month == 10 && t.day > 4 && t.day < 15)
    return fail("1582-10-05 to 1582-10-14 do not exist (the Julian calendar ends on the 4th, the Gregorian starts on the 15th)");
  if (t.hour > 23 || t.minute > 59 || t.second >= 61) return fail("time of day out of range");
  // To UTC: subtract the offset, carrying over days.
  if (offset_min != 0) {
    int total = t.hour * 60 + t.minute - offset_min;
    int day_shift = 0;
    while (total < 0) total += 1440, --day_shift;
    while (total >= 1440) total -= 1440, ++day_shift;
    t.hour = total / 60, t.minute = total % 60;
    t.day += day_shift;
    if (t.day < 1) {
      if (--t.month < 1) t.month = 12, --t.year;
      t.day = days_in_month(t.year, t.month);
    } else if (t.day > days_in_month(t.year, t.month)) {
      t.day = 1;
      if (++t.month > 12) t.month = 1, ++t.year;
    }
  }
  // In UTC (an offset can move the date into another year).
  if (t.year < -2000 || t.year > 6000) return fail("year out of the SPA's range -2000 to 6000");
  return t;
}

std::string format_utc_time(const UtcTime& t) {
  char buf[80];
  // Milliseconds, truncated (never rounded up into the next second).
  const long ms = static_cast<long>(std::floor(t.second * 1000.0 + 1e-6));
  const long whole = ms / 1000, frac = ms % 1000;
  char year[16];
  std::snprintf(year, sizeof year, t.year < 0 ? "-%04d" : "%04d", t.year < 0 ? -t.year : t.year);
  if (frac > 0)
    std::snprintf(buf, sizeof buf, "%s-%02d-%02dT%02d:%02d:%02ld.%03ldZ", year, t.month, t.day, t.hour, t.minute, whole, frac);
  else
    std::snprintf(buf, sizeof buf, "%s-%02d-%02dT%02d:%02d:%02ldZ", year, t.month, t.day, t.hour, t.minute, whole);
  return buf;
}

SolarPosition solar_position(double jd_utc, double latitude_deg, double longitude_deg, double height_m,
                             const SolarConditions& c) {
  // -2000-01-01T00:00Z (Julian calendar) to 6001-01-01T00:00Z (Gregorian), excluded.
  require(std::isfinite(jd_utc) && jd_utc >= 990557.5 && jd_utc < 3912880.5, "time",
          "outside the SPA's range (years -2000 to 6000)");
  require(latitude_deg >= -90 && latitude_deg <= 90, "latitude_deg", "must be in [-90, 90]");
  require(longitude_deg >= -180 && longitude_deg <= 180, "longitude_deg", "must be in [-180, 180]");
  require(height_m >= -6500000 && height_m <= 100000, "height_m", "must be in [-6500000, 100000] m");
  require(c.pressure_hpa > 0 && c.pressure_hpa <= 5000, "pressure_hpa", "must be in (0, 5000] hPa");
  require(c.temperature_c > -273 && c.temperature_c <= 6000, "temperature_c", "must be in (-273, 6000] deg C");
  require(c.delta_t_s >= -8000 && c.delta_t_s <= 8000, "delta_t_s", "must be in [-8000, 8000] s");
  require(c.delta_ut1_s > -1 && c.delta_ut1_s < 1, "delta_ut1_s", "must be in (-1, 1) s");
  require(c.atmospheric_refraction_deg >= 0 && c.atmospheric_refraction_deg <= 2, "atmospheric_refraction_deg",
          "must be in [0, 2] deg");

  SolarPosition p{};
  // 3.1 Julian day (UT1), ephemeris day, centuries and millennium.
  p.jd = jd_utc + c.delta_ut1_s / 86400.0;
  p.jde = p.jd + c.delta_t_s / 86400.0;
  const double jc = (p.jd - 2451545.0) / 36525.0;
  const double jce = (p.jde - 2451545.0) / 36525.0;
  const double jme = jce / 10.0;

  // 3.2 Earth heliocentric longitude, latitude and radius vector: L = (L0 +
  // L1 jme + L2 jme^2 + ...) / 1e8 radians.
  auto poly = [jme](std::initializer_list<double> coeffs) {
    double s = 0, p = 1;
    for (double k : coeffs) s += k * p, p *= jme;
    return s / 1e8;
  };
  p.L_deg = limit360(deg(poly({series(kL0, jme), series(kL1, jme), series(kL2, jme), series(kL3, jme),
                               series(kL4, jme), series(kL5, jme)})));
  p.B_deg = deg(poly({series(kB0, jme), series(kB1, jme)}));
  p.R_au = poly({series(kR0, jme), series(kR1, jme), series(kR2, jme), series(kR3, jme), series(kR4, jme)});

  // 3.3 Geocentric longitude and latitude.
  const double theta_deg = limit360(p.L_deg + 180.0);
  const double beta_deg = -p.B_deg;

  // 3.4 Nutation in longitude and obliquity (eqs. 15-24).
  const double x[5] = {
      poly3(297.85036, 445267.111480, -0.0019142, 1.0 / 189474.0, jce),  // mean elongation of the moon
      poly3(357.52772, 35999.050340, -0.0001603, -1.0 / 300000.0, jce),  // mean anomaly of the sun
      poly3(134.96298, 477198.867398, 0.0086972, 1.0 / 56250.0, jce),    // mean anomaly of the moon
      poly3(93.27191, 483202.017538, -0.0036825, 1.0 / 327270.0, jce),   // moon's argument of latitude
      poly3(125.04452, -1934.136261, 0.0020708, 1.0 / 450000.0, jce)};   // ascending node of the moon
  double dpsi = 0, deps = 0;
  for (const NutationTerm& t : kNutation) {
    double arg = 0;
    for (int j = 0; j < 5; ++j) arg += x[j] * t.y[j];
    arg = rad(arg);
    dpsi += (t.a + t.b * jce) * std::sin(arg);
    deps += (t.c + t.d * jce) * std::cos(arg);
  }
  p.delta_psi_deg = dpsi / 36000000.0;
  p.delta_epsilon_deg = deps / 36000000.0;

  // 3.5 True obliquity of the ecliptic (eqs. 24-25), U = jme / 10.
  const double u = jme / 10.0;
  const double eps0_arcsec =
      84381.448 +
      u * (-4680.93 +
           u * (-1.55 + u * (1999.25 + u * (-51.38 + u * (-249.67 + u * (-39.05 + u * (7.12 + u * (27.87 + u * (5.79 + u * 2.45)))))))));
  p.epsilon_deg = eps0_arcsec / 3600.0 + p.delta_epsilon_deg;

  // 3.6-3.7 Aberration and the apparent sun longitude.
  const double dtau_deg = -20.4898 / (3600.0 * p.R_au);
  p.lambda_deg = theta_deg + p.delta_psi_deg + dtau_deg;

  // 3.8 Apparent sidereal time at Greenwich.
  const double nu0 = limit360(280.46061837 + 360.98564736629 * (p.jd - 2451545.0) + jc * jc * (0.000387933 - jc / 38710000.0));
  p.nu_deg = nu0 + p.delta_psi_deg * std::cos(rad(p.epsilon_deg));

  // 3.9-3.10 Geocentric right ascension and declination.
  const double lam = rad(p.lambda_deg), eps = rad(p.epsilon_deg), bet = rad(beta_deg);
  p.alpha_deg = limit360(deg(std::atan2(std::sin(lam) * std::cos(eps) - std::tan(bet) * std::sin(eps), std::cos(lam))));
  const double sin_delta = std::sin(bet) * std::cos(eps) + std::cos(bet) * std::sin(eps) * std::sin(lam);
  p.delta_deg = deg(std::asin(std::fmax(-1.0, std::fmin(1.0, sin_delta))));

  // 3.11 Observer local hour angle.
  p.H_deg = limit360(p.nu_deg + longitude_deg - p.alpha_deg);

  // 3.12 Topocentric right ascension, declination and hour angle (eqs. 33-41).
  const double xi = rad(8.794 / (3600.0 * p.R_au));
  const double phi = rad(latitude_deg);
  const double uu = std::atan(0.99664719 * std::tan(phi));  // tan(+-90 deg) is finite in double: atan gives +-pi/2
  const double xx = std::cos(uu) + height_m / 6378140.0 * std::cos(phi);
  const double yy = 0.99664719 * std::sin(uu) + height_m / 6378140.0 * std::sin(phi);
  const double H = rad(p.H_deg), delta = rad(p.delta_deg);
  const double dalpha = std::atan2(-xx * std::sin(xi) * std::sin(H), std::cos(delta) - xx * std::sin(xi) * std::cos(H));
  p.alpha_prime_deg = p.alpha_deg + deg(dalpha);
  const double delta_p = std::atan2((std::sin(delta) - yy * std::sin(xi)) * std::cos(dalpha),
                                    std::cos(delta) - xx * std::sin(xi) * std::cos(H));
  p.delta_prime_deg = deg(delta_p);
  p.H_prime_deg = p.H_deg - deg(dalpha);

  // 3.13 Topocentric elevation without refraction, the refraction correction
  // (only with the sun above the horizon, as in NREL's implementation), zenith.
  const double hp = rad(p.H_prime_deg);
  const double sin_e0 = std::sin(phi) * std::sin(delta_p) + std::cos(phi) * std::cos(delta_p) * std::cos(hp);
  const double e0 = deg(std::asin(std::fmax(-1.0, std::fmin(1.0, sin_e0))));
  double de = 0;
  if (e0 >= -(0.26667 + c.atmospheric_refraction_deg))
    de = (c.pressure_hpa / 1010.0) * (283.0 / (273.0 + c.temperature_c)) * 1.02 /
         (60.0 * std::tan(rad(e0 + 10.3 / (e0 + 5.11))));
  const double e = e0 + de;
  p.elevation_deg = e;
  p.zenith_deg = 90.0 - e;

  // 3.14 Azimuth: astronomers' Gamma (from south, westward), then Phi from north, eastward.
  const double gamma =
      limit360(deg(std::atan2(std::sin(hp), std::cos(hp) * std::sin(phi) - std::tan(delta_p) * std::cos(phi))));
  p.azimuth_deg = limit360(gamma + 180.0);
  p.incidence_deg = p.zenith_deg;
  return p;
}

}  // namespace beeview::geo
