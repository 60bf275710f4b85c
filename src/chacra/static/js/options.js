// The Build options: drawn from the server's one table of options and ranges (GET /api/options),
// checked in the field as the server checks them, kept in the document.

/** The table used when the server cannot be asked (the same three options the server starts with). */
export const FALLBACK = [
  { key: "alpha", label: "Safety angle", kind: "number", default: 35, minimum: 20, maximum: 50, unit: "°", help: "" },
  { key: "min_transmission", label: "Min. transmission angle", kind: "number", default: 25, minimum: 0, maximum: 60, unit: "°", help: "" },
  { key: "seed", label: "Seed", kind: "integer", default: 0, minimum: 0, maximum: 4294967295, unit: "", help: "" },
];

export function rangeText(option) {
  const unit = option.unit === "°" || !option.unit ? option.unit || "" : ` ${option.unit}`;
  return `from ${option.minimum}${unit} to ${option.maximum}${unit}`;
}

/** Check what was typed: {ok, value} or {ok: false, message}. */
export function checkOption(option, raw) {
  if (option.kind === "boolean") return { ok: true, value: Boolean(raw) };
  const text = String(raw ?? "").trim();
  const value = Number(text);
  if (!text || !Number.isFinite(value)) return { ok: false, message: `${option.label}: expected a number ${rangeText(option)}` };
  if (option.kind === "integer" && !Number.isInteger(value)) return { ok: false, message: `${option.label}: expected a whole number ${rangeText(option)}` };
  if (value < option.minimum || value > option.maximum) return { ok: false, message: `${option.label} must be ${rangeText(option)} (not ${text})` };
  return { ok: true, value };
}

/** Options each in range that disagree (as the server's build refuses them): {key, message} or null. */
export function checkTogether(values, table) {
  const label = (key) => table.find((o) => o.key === key)?.label || key;
  if (values.pin != null && values.hole != null && values.hole <= values.pin) {
    return { key: "hole", message: `${label("hole")} must be larger than the ${label("pin").toLowerCase()} (${values.pin} mm) for the parts to turn (not ${values.hole})` };
  }
  if (values.alpha_min != null && values.alpha_max != null && values.alpha_min > values.alpha_max) {
    return { key: "alpha_min", message: `${label("alpha_min")} must not be above the ${label("alpha_max").toLowerCase()} (${values.alpha_max}°) (not ${values.alpha_min})` };
  }
  return null;
}
