// The upload panel: a ROS map (its .yaml with the .png / .pgm) or a point cloud (.pcd, .ply)
// sent with progress; a cloud's import job followed to its report.
import { getJson, upload } from './api.js';
import { showImportReport } from './import_report.js';
import { $ } from './page.js';

export class UploadPanel {
  constructor(page) { this.page = page; }

  async send(files) {
    const { ui, say } = this.page;
    const list = [...files];
    const ext = (f) => f.name.split('.').pop().toLowerCase();
    const cloud = list.find((f) => ['pcd', 'ply'].includes(ext(f)));
    const yaml = list.find((f) => ['yaml', 'yml'].includes(ext(f)));
    const image = list.find((f) => ['png', 'pgm'].includes(ext(f)));
    const file = cloud || image;
    if (!file) { say('Choose a point cloud (.pcd, .ply) or a ROS map (.yaml with its .png/.pgm)'); return; }
    const name = file.name.replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9_-]/g, '_').slice(0, 64) || 'upload';
    let path = `/api/v1/maps?name=${encodeURIComponent(name)}&format=${cloud ? ext(cloud) : ext(image)}`;
    if (!cloud) {
      if (!yaml) { say('A ROS map needs its .yaml: choose both files together'); return; }
      path += `&yaml=${encodeURIComponent(await yaml.text())}`;
    }
    const hadMap = !ui.is('no_map');
    ui.fire('upload');
    $('upload-status').hidden = false;
    const progress = (f, text) => { $('upload-progress').value = f; $('upload-text').textContent = text; };
    const hideLater = (ms) => setTimeout(() => { if (!ui.is('uploading')) $('upload-status').hidden = true; }, ms);
    try {
      progress(0, 'sending 0 %');
      const res = await upload(path, file, (f) => progress(f, `sending ${Math.round(f * 100)} %`));
      showImportReport(null);
      if (res.job) {
        for (;;) {
          const j = await getJson(`/api/v1/jobs/${res.job.id}`);
          progress(j.progress, `import: ${j.stage} ${Math.round(j.progress * 100)} %`);
          if (j.state === 'done') { showImportReport(j.result?.report); break; }
          if (j.state === 'failed' || j.state === 'cancelled') throw new Error(j.error?.message || `import ${j.state}`);
          await new Promise((r) => setTimeout(r, 250));
        }
      }
      progress(1, 'done 100 %');
      hideLater(4000);
      ui.fire('uploaded');
      await this.page.maps.load(name);
      say(`Map '${name}' uploaded`, 'info');
    } catch (e) {
      progress(0, 'rejected');
      hideLater(8000);
      say(`Upload rejected: ${e.message}`);
      ui.fire(hadMap ? 'rejected' : 'rejected_without_map');
    }
  }

  bind() {
    $('upload-input').onchange = (e) => { this.send(e.target.files); e.target.value = ''; };
  }
}
