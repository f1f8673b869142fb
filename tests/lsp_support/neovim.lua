-- Neovim (0.7 and later) as the client of `tidegraph lsp`: opens a graph, types a typo into
-- it, waits for the diagnostic and writes what Neovim received, one line each, to TG_OUT.
local out = assert(io.open(vim.env.TG_OUT, 'w'))
vim.cmd('edit ' .. vim.fn.fnameescape(vim.env.TG_FILE))
local buf = vim.api.nvim_get_current_buf()
local id = vim.lsp.start_client({ name = 'tidegraph', cmd = { vim.env.TG_BIN, 'lsp' }, root_dir = vim.env.TG_ROOT })
vim.lsp.buf_attach_client(buf, id)
local ready = vim.wait(30000, function()
  local c = vim.lsp.get_client_by_id(id)
  return c ~= nil and c.initialized
end, 20)
if not ready then out:write('no client\n') out:close() vim.cmd('qa!') end
-- The first clean publish, then the typo: `output: "frame"` becomes `output: "frme"`.
vim.wait(2000, function() return false end, 50)
for i, line in ipairs(vim.api.nvim_buf_get_lines(buf, 0, -1, false)) do
  local s = line:find('output: "frame"', 1, true)
  if s then
    vim.api.nvim_buf_set_text(buf, i - 1, s - 1 + 9, i - 1, s - 1 + 14, { 'frme' })
    break
  end
end
vim.wait(30000, function() return #vim.diagnostic.get(buf) > 0 end, 20)
for _, d in ipairs(vim.diagnostic.get(buf)) do
  local first = d.message:gsub('\n.*', '')
  out:write(string.format('%d:%d: %s [%s] %s\n', d.lnum + 1, d.col + 1, d.source or '', tostring(d.code or (d.user_data and d.user_data.lsp and d.user_data.lsp.code)), first))
end
out:close()
vim.cmd('qa!')
