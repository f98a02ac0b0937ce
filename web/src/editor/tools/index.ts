/**
 * The tools, in toolbar order. Adding a tool is one file in this folder exporting a `ToolSpec`
 * and one line here.
 */
import type { ToolSpec } from "./tool";
import { selectTool } from "./select";
import { pointsTool } from "./points";
import { penTool } from "./pen";

export const TOOLS: readonly ToolSpec[] = [
  selectTool,
  pointsTool,
  penTool,
];
