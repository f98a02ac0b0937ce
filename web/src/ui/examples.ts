/** The example gallery: every scene in the repository's examples/ folder, bundled as text. */
const files = import.meta.glob("../../../examples/*.json", { query: "?raw", import: "default", eager: true }) as Record<
  string,
  string
>;

export interface Example {
  name: string;
  text: string;
}

export const examples: Example[] = Object.entries(files)
  .map(([path, text]) => ({ name: path.replace(/^.*\//, "").replace(/\.json$/, ""), text }))
  .sort((a, b) => a.name.localeCompare(b.name));

/** The example the editor opens on first start: the eye (paper Fig. 9–10) when there is one. */
export function startExample(): Example | undefined {
  return examples.find((e) => /eye/i.test(e.name)) ?? examples[0];
}
