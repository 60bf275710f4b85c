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
