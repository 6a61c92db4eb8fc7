// Files in and out of the page: save text as a download, read a picked file as text.

/** Offer `text` as a download named `name`. */
export function download(name, text, type = 'text/plain') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** Largest scene file read, in bytes (the core's limit too). */
export const MAX_FILE_BYTES = 1 << 20;

/** Call `onText(text, name)` whenever a file is chosen in `input` (type=file), however it was
 * chosen (its button, or a test setting the files directly). */
export function onFilePicked(input, onText, onError) {
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (!f) return;
    if (f.size > MAX_FILE_BYTES) {
      input.value = '';
      onError(new Error(`${f.name} is ${f.size} bytes, the limit is ${MAX_FILE_BYTES}`));
      return;
    }
    f.text().then((t) => {
      input.value = '';
      onText(t, f.name);
    }, onError);
  });
}
