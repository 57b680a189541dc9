/**
 * Caps text that error messages echo back from input (a joint name, a token, a clip name): a
 * hostile or broken file must not make a message megabytes long.
 */

/** Longest echoed text, characters. */
export const ECHO_LIMIT = 200;

/**
 * `text` itself when it is at most `limit` characters; otherwise its first `limit` characters, an
 * ellipsis and its total length: `JJJ... (100000 characters)`.
 */
export function echo(text: string, limit = ECHO_LIMIT): string {
  return text.length <= limit ? text : `${text.slice(0, limit)}... (${text.length} characters)`;
}
